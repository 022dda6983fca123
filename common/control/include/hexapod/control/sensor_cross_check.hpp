#pragma once
// A second opinion on the six sensors: the actuators' motor encoders. With six sensors for six
// axes the forward kinematics has no residual, so a stuck, jumping, drifting or noisy sensor
// channel becomes the pose. The motor positions, with the series compliance taken out (the
// encoder reads the motor side of the spring: actuator length = motor position - F / k),
// predict the actuator lengths; inverse kinematics of the estimated pose gives the expected
// ones. Their difference d_a, mapped into sensor space, r_s = J_s J_a^-1 d_a, is to first order
// -e for a sensor error e: a channel's error shows on that channel alone, so the check names
// it. The drive force the feedback reports is not the spring force (friction, motor inertia,
// damper): the friction and inertia are modelled from the motor motion, the rest bounded.
// Thresholds come from those bounds: docs/faults.md, "The sensor cross-check".
// No allocation per sample.
#include "hexapod/kinematics/geometry.hpp"
#include "hexapod/kinematics/pose.hpp"

#include <array>
#include <cstdint>

namespace hexapod::control {

inline constexpr int kCrossCheckMaxWindow = 256;  ///< samples, of the rms and bias windows

struct CrossCheckParams {
  LegSet actuators;
  LegSet sensors;
  double sample_period = 1e-3;  ///< s, of the sensor samples (the sequence counts them)
  // The drive train (common/plant's model; the simulator's config or the drive's data sheet).
  double stiffness = 2e8;          ///< N/m, series spring between motor and leg
  double reflected_mass = 50;      ///< kg, motor + screw on the leg axis
  double viscous_friction = 2e3;   ///< N s/m
  double coulomb_friction = 100;   ///< N, modelled as Fc tanh(v / coulomb_velocity)
  double coulomb_velocity = 1e-3;  ///< m/s
  /// N s/m, the spring's damper: with the reflected mass it sets how fast the motor mode rings
  /// down after a step of the drive force (2 m / c), which the 1 kHz positions cannot follow.
  double damping = 2e4;
  /// N, a drive force step per sample larger than this is not the loop's (nominal steps are
  /// tens of N): the check holds for the ring-down.
  double force_step = 1000;
  // Error bounds the thresholds are derived from (docs/faults.md).
  /// N, bound on the unmodelled drive force - spring force at any sample (damper, servo, the
  /// motor acceleration from differenced positions, the friction model's error)
  double force_error = 60;
  double force_bias = 20;              ///< N, its slowly varying part (Coulomb known to 20 %)
  double force_rms = 30;               ///< N, its sample-to-sample rms
  double stiffness_tolerance = 0.005;  ///< relative error of `stiffness`
  double encoder_resolution = 5e-9;    ///< m, quantum of the motor positions
  double sensor_resolution = 5e-9;     ///< m, quantum of the sensor lengths
  double sensor_noise = 5e-9;          ///< m, 1 sigma per reading
  double instant_sigmas = 6;           ///< the instantaneous test's noise allowance, in sigmas
  double margin = 2;                   ///< every derived threshold times this
  double min_threshold = 2e-7;         ///< m, floor of the instantaneous threshold
  int rms_window = 32;                 ///< samples of the rms test
  int bias_window = 16;                ///< samples of the slow-bias (mean) test
  double baseline_time = 10;           ///< s, time constant of the baseline while healthy
  int learn_samples = 100;             ///< samples averaged into the first baseline
  double max_baseline = 2e-5;  ///< m, a larger start-up offset is a fault, not a calibration
  int settle_samples = 20;     ///< after a brake release (transients), tests paused
  int clear_samples = 50;      ///< consecutive samples below half the thresholds to clear
  int feedback_timeout = 20;   ///< sensor samples without a matched feedback -> off
};
/// Throws std::invalid_argument naming the field.
void validate(const CrossCheckParams& p);

/// One actuator feedback: the motor positions and drive forces of one sensor sample.
struct DriveSample {
  std::uint64_t seq = 0;  ///< the sensor sample (simulator step) the positions were read at
  Vector6d motor_position = Vector6d::Zero();  ///< m
  Vector6d force = Vector6d::Zero();           ///< N, drive force (+ pushes the platform out)
  bool brake = true;                           ///< brakes engaged
};

enum class CrossCheckState : std::uint8_t {
  Off = 0,   ///< no feedback yet, or none matched for feedback_timeout samples
  Waiting,   ///< feedback, but braked since start: no spring force known yet
  Settling,  ///< after a brake release
  Learning,  ///< averaging the first baseline
  Armed,     ///< checking every matched sample
};

enum class CrossCheckTest : std::uint8_t { None = 0, Instant, Rms, Bias, Calibration };
const char* toString(CrossCheckState s) noexcept;
const char* toString(CrossCheckTest t) noexcept;

struct CrossCheckResult {
  CrossCheckState state = CrossCheckState::Off;
  bool holding = false;  ///< last sample braked or ringing after a drive force step: no new trip
  bool tripped = false;  ///< a channel disagrees (held until it agrees again)
  int channel = 0;       ///< tripped: 1-6
  CrossCheckTest test = CrossCheckTest::None;
  double figure = 0;                     ///< m, tripped: the test's figure on `channel` at the trip
  double threshold = 0;                  ///< m, and its threshold
  Vector6d residual = Vector6d::Zero();  ///< m, r_s - baseline, last checked sample
  Vector6d instant = Vector6d::Zero();   ///< m, instantaneous thresholds there
  Vector6d rms_threshold = Vector6d::Zero();   ///< m
  Vector6d bias_threshold = Vector6d::Zero();  ///< m
  /// The last checked sample's largest figure / threshold over the channels, per test
  /// (instant, rms, bias): how close nominal motion comes to a trip.
  std::array<double, 3> ratio{};
  Vector6d baseline = Vector6d::Zero();  ///< m
  std::uint64_t checked = 0;             ///< samples checked
  std::uint64_t unmatched = 0;           ///< feedbacks whose sample was not (or no longer) kept
  std::uint64_t transients = 0;          ///< samples held for a drive force step
  /// "sensor 3: cross-check 12.3 um > 2.1 um (instant)" or the state; rewritten only at a change.
  char text[120] = "cross-check off: no actuator feedback yet";
};

class SensorCrossCheck {
 public:
  explicit SensorCrossCheck(const CrossCheckParams& p);  ///< validates
  /// The estimated pose of sensor sample `seq` (only samples with a pose).
  void addPose(std::uint64_t seq, const Pose& pose) noexcept;
  /// Checks the sample the feedback belongs to when its pose is kept; a repeat is ignored.
  const CrossCheckResult& onFeedback(const DriveSample& fb) noexcept;
  /// Once per sensor sample, after onFeedback: counts samples without a matched feedback.
  void tick() noexcept;
  const CrossCheckResult& result() const noexcept { return out_; }
  const CrossCheckParams& params() const noexcept { return p_; }

 private:
  void check(const Pose& pose, const DriveSample& fb);
  void setState(CrossCheckState s);  // rewrites the text (unless tripped) at a change
  void trip(int channel, CrossCheckTest t, double figure, double threshold);
  void resetWindows();

  CrossCheckParams p_;
  static constexpr int kPoses = 16;
  struct Kept {
    std::uint64_t seq = 0;
    Pose pose;
  };
  std::array<Kept, kPoses> poses_{};
  std::array<Vector6d, kCrossCheckMaxWindow>
      window_{};  // r_s - baseline, the last max(rms, bias) samples
  int window_fill_ = 0, window_next_ = 0;
  Vector6d sum_ = Vector6d::Zero();  // learning
  Vector6d force_baseline_ = Vector6d::Zero();
  // N, N m: J_a^T of the spring forces at rest (the static load about the platform origin)
  Vector6d static_wrench_ = Vector6d::Zero();
  std::uint64_t last_seq_ = 0;
  Vector6d last_xm_ = Vector6d::Zero(), last_vm_ = Vector6d::Zero();
  Vector6d last_force_ = Vector6d::Zero();
  int ring_hold_ = 0;                 // samples left of a ring-down
  int ring_next_ = 0;                 // a ring-down starting at the next checked sample
  Vector6d step_ = Vector6d::Zero();  // N, |drive force step| of the last sample
  bool pending_ = false;              // the last sample was over a threshold
  Vector6d pending_score_ = Vector6d::Zero();
  bool have_last_ = false, was_braked_ = true;
  int phase_count_ = 0, quiet_ = 0, since_match_ = 0;
  bool learned_ = false;
  CrossCheckResult out_;
};

}  // namespace hexapod::control
