#pragma once
// hexapod-bench faults: a participant of its own that keeps every sample of the topics the
// measurement needs (truth, amplifier status and drive, setpoint, actuator command), each with
// its arrival time on this process's monotonic clock, and publishes SimFault.
#include "hexapod/dds/node.hpp"

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

namespace hexapod::bench::faults {

/// The move_id of the fuzzer's garbage setpoints, so the observer does not take them as the plan.
inline constexpr std::uint64_t kFuzzMoveId = 0xF022F022F022F022ull;

/// ns on this process's steady clock.
std::uint64_t steadyNs();

struct PoseRec {
  std::uint64_t seq = 0, recv_ns = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  std::uint32_t sensor_fault = 0, actuator_fault = 0;  // truth: bit n = channel n has a fault
  std::array<double, 6> sensor_length{};               // truth: m, the true sensor lengths
  bool enable = false, in_motion = false;              // setpoint
};

struct BrakeRec {
  std::uint64_t seq = 0, recv_ns = 0;
  bool brake = false;
  std::array<double, 6> force_n{};  // status: the force each drive delivers; drive: the demand
};

struct CommandRec {
  std::uint64_t seq = 0, recv_ns = 0;
  bool force = false;
  std::uint32_t state = 0, fault_code = 0;
};

/// The sensor cross-check of one PlatformState: per channel its instantaneous threshold (m, 0
/// while not armed).
struct CheckRec {
  std::uint64_t seq = 0;
  std::array<double, 6> threshold_m{};
};

/// What the observer kept since the last clear().
struct Series {
  std::vector<PoseRec> truth, setpoint;
  std::vector<CheckRec> check;
  std::vector<BrakeRec> status, drive;  // status: brake_engaged (amplifiers); drive: brake asked
  std::vector<CommandRec> command;
};

class Observer {
 public:
  explicit Observer(dds::Node& node);
  ~Observer();
  void clear();
  Series snapshot() const;
  /// The newest truth seq seen (0: none).
  std::uint64_t lastTruthSeq() const;
  std::uint64_t lastSetpointSeq() const;
  bool lastSetpointInMotion() const;
  /// Publishes one SimFault (kind, channel, value) and returns its id.
  std::uint64_t inject(msg::SimFaultKind kind, unsigned channel, double value);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hexapod::bench::faults
