#pragma once
// hexapod-bench faults: one scenario's system: the recorder (writing into the scenario's
// folder) and every service of the loop as separate processes on a private domain, this
// bench's participant (dds::Monitor for the TCS commands, Observer for the measurement), and
// the steps every scenario shares: enable, move, restart a killed service, recover, read the
// recording back with hexapod-log.
#include "hexapod/dds/launcher.hpp"
#include "hexapod/dds/monitor.hpp"
#include "observer.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <string>

namespace hexapod::bench::faults {

struct SystemSetup {
  int domain = 130;
  dds::ClockMode clock = dds::ClockMode::Lockstep;
  std::string dir;  ///< the scenario's folder: logs/, rec/
  std::string log_level = "info";
  /// DDS-Security: throw-away identities in dir/pki, every service secure, the TCS commands as
  /// `operator` and the faults from a second participant as `injector` (the one identity
  /// allowed to write hexapod/sim/Fault). The fuzz scenario's writers are then refused.
  bool secure = false;
};

/// The services' refusal counters as recorded (their Health text and ActuatorFeedback.refused).
struct RecordedRefusals {
  bool read = false;                        // both topics exported from the recording
  std::uint64_t setpoints = 0, states = 0;  // controller: "refused N setpoints, M states"
  std::uint64_t sensor_samples = 0;         // state_estimator: "refused N sensor samples"
  std::uint64_t commands = 0;               // actuator_io: ActuatorFeedback.refused
};

class FaultSystem {
 public:
  explicit FaultSystem(SystemSetup setup);
  ~FaultSystem();  ///< stops every process it started
  FaultSystem(const FaultSystem&) = delete;
  FaultSystem& operator=(const FaultSystem&) = delete;

  /// Recorder first (so it discovers every writer), then the loop; waits until the loop runs
  /// with a valid estimate. Throws with the reason when it does not come up.
  void start();
  bool enable(std::string& why);
  /// CLEAR_FAULT, DISABLE (so that the enable is an edge), then enable().
  bool clearAndEnable(std::string& why);
  /// SET_LIMITS: the pivot's translation velocity limit (m/s); false when refused.
  bool setSpeed(double mps);
  /// Starts a relative move (m); returns the planned duration (s), or < 0 when not accepted.
  double startMove(const std::array<double, 3>& by_m, std::uint64_t* id = nullptr);
  /// Waits until `steps` simulated steps passed since `from_seq` (true) or `timeout_s` wall.
  bool waitSteps(std::uint64_t from_seq, std::uint64_t steps, double timeout_s) const;
  /// Restarts a killed or stopped service of the loop (a new process, same command line).
  void restart(const std::string& service);
  /// Clear + enable + a move that completes (ack COMPLETED); `why` says what failed.
  bool recover(std::string& why);
  /// Stops the recorder (its segments closed) and looks in the recording, with hexapod-log,
  /// for the fault recorded between wall times `after_wall_ns` (the injection) and
  /// `before_wall_ns` (the recovery's first command: what it causes does not count): a Health
  /// sample in STATE_FAULT or
  /// with a reason (controller, actuator_io, state_estimator, encoder_io, trajectory_planner),
  /// else an ActuatorCommand with a fault code or input_stale. `what` says which was found.
  bool recorded(std::uint64_t after_wall_ns, std::uint64_t before_wall_ns, std::string& what);
  /// The largest refusal counts recorded between the two wall times (stops the recorder).
  RecordedRefusals recordedRefusals(std::uint64_t after_wall_ns, std::uint64_t before_wall_ns);

  dds::Monitor& monitor() { return *monitor_; }
  Observer& observer() { return *observer_; }
  dds::ProcessGroup& group() { return group_; }
  dds::Node& node() { return *node_; }
  const dds::SystemOptions& options() const { return options_; }
  double periodS() const { return 1e-3; }

 private:
  bool command(msg::CommandKind kind, std::initializer_list<msg::AckResult> results,
               double timeout_s, msg::CommandAck* ack = nullptr,
               const std::array<double, 3>& by_m = {0, 0, 0});
  void stopRecorder();
  /// hexapod-log export of one topic of the recording (the recorder stopped first) as JSONL.
  bool exportTopic(const std::string& topic, const std::string& out);
  SystemSetup setup_;
  bool recorder_stopped_ = false;
  dds::SystemOptions options_;
  dds::ProcessGroup group_;
  std::unique_ptr<dds::Node> node_;
  std::unique_ptr<dds::Node> inject_node_;  ///< secure: the Observer's, as injector
  std::unique_ptr<dds::Monitor> monitor_;
  std::unique_ptr<Observer> observer_;
  int restarts_ = 0;
  double move_sign_ = 1;
};

}  // namespace hexapod::bench::faults
