#pragma once
// The simulated hexapod: a rigid payload on six force actuators, measured by six linear
// sensors. Per actuator: servo (first-order lag on the force command, saturation) -> motor /
// screw (reflected mass, viscous + smoothed Coulomb friction, optional brake) -> series
// compliance (spring + damper) -> leg. The motor encoder reads the motor side of the spring,
// so under load it differs from the actuator (joint-to-joint) length by F/k. Sensors:
// quantisation, white noise, per-channel systematic error, fault injection. The telescope
// around it: a time-varying elevation (gravity direction), thermal growth of actuators,
// structure, sensor mounts and bars (hexapod::ThermalModel), and an external wrench on the
// payload (wind, plant/wind.hpp); docs/precision.md.
// Integrated by fixed-step RK4 substeps inside each step(). See docs/control.md.
#include "hexapod/kinematics/environment.hpp"
#include "hexapod/kinematics/geometry.hpp"
#include "hexapod/kinematics/pose.hpp"
#include "hexapod/kinematics/statics.hpp"

#include <array>
#include <cstdint>
#include <random>

namespace hexapod::plant {

/// One actuator's drive train (all six share it). Lengths are leg lengths (m).
struct ActuatorParams {
  double stiffness = 2e8;             ///< N/m, series spring (screw, nut, joints, mounts)
  double damping = 2e4;               ///< N s/m, in parallel with the spring
  double reflected_mass = 50;         ///< kg, motor + screw inertia reflected to the leg axis
  double viscous_friction = 2e3;      ///< N s/m, on the motor velocity
  double coulomb_friction = 100;      ///< N, smoothed: Fc tanh(v / coulomb_velocity)
  double coulomb_velocity = 1e-3;     ///< m/s, smoothing velocity of the Coulomb term
  double force_limit = 5e4;           ///< N, amplifier saturation (symmetric)
  double servo_time_constant = 3e-4;  ///< s, first-order lag of the current (force) loop
  double encoder_resolution = 5e-9;   ///< m, quantum of motorPositions() (0: none)
};

struct SensorParams {
  double resolution = 5e-9;          ///< m, quantum (LC183: 5 nm)
  double noise_sigma = 0;            ///< m, white noise, standard deviation
  double systematic_half_range = 0;  ///< m, per-channel constant error, uniform in +-this
  std::uint64_t seed = 1;            ///< RNG seed (noise and systematic errors)
};

struct PlantParams {
  LegSet actuators;
  LegSet sensors;
  Payload payload;                        ///< the whole moving mass (platform + instrument)
  double elevation = 1.5707963267948966;  ///< rad, telescope elevation (pi/2: zenith)
  double g0 = 9.80665;                    ///< m/s^2
  ActuatorParams actuator;
  SensorParams sensor;
  double substep = 5e-5;  ///< s, internal RK4 step (20 kHz)
  Pose initial_pose;      ///< the plant starts at rest here, legs loaded statically
  /// Expansion coefficients (all 0: no growth). The plant starts with every part at
  /// thermal.reference_temperature; setTemperatures() changes them.
  ThermalModel thermal;
};

/// Throws std::invalid_argument naming the field.
void validate(const PlantParams& p);

enum class SensorFault : std::uint8_t {
  None = 0,
  Stuck = 1,    ///< the channel keeps reporting the value it had when the fault began
  Dropped = 2,  ///< no signal: status bit kStatusNoSignal, value NaN
  Jump = 3,     ///< the reading jumps by a fixed offset and stays there (status still OK)
  Noise = 4,    ///< white noise of a given rms added to the reading (status still OK)
  Drift = 5,    ///< an offset growing at a given rate from the injection on (status still OK)
};

enum class ActuatorFault : std::uint8_t {
  None = 0,
  Dead = 1,       ///< the drive delivers zero force whatever the command
  Saturated = 2,  ///< the drive delivers a fixed force (within +-force_limit) whatever the command
  Partial = 3,    ///< the drive delivers a fraction (gain) of its force
};

/// Per-channel status bits of a sensor reading.
inline constexpr std::uint8_t kStatusOk = 0;
inline constexpr std::uint8_t kStatusNoSignal = 1;

struct SensorReading {
  double time = 0;                       ///< s, plant time of the sample
  std::uint64_t sequence = 0;            ///< counts readSensors() calls
  Vector6d lengths = Vector6d::Zero();   ///< m, NaN for a channel without signal
  std::array<std::uint8_t, 6> status{};  ///< kStatusOk or bits
  bool allOk() const {
    for (auto s : status)
      if (s != kStatusOk) return false;
    return true;
  }
};

class Plant {
 public:
  /// Validates and starts at rest at params.initial_pose (statically loaded).
  explicit Plant(const PlantParams& params);

  /// Puts the plant at rest at `pose`: zero velocities, leg forces holding the payload,
  /// motor positions and servo forces consistent with them. Clears no faults.
  void reset(const Pose& pose);

  /// Advances by dt (s) with the force command held (zero-order hold), in RK4 substeps of
  /// at most params.substep. Non-finite commands are treated as zero.
  void step(const Vector6d& force_command, double dt);

  /// Telescope elevation (rad): turns gravity in the base frame (gravityAtElevation). The
  /// telescope's own rotation rate is neglected (docs/precision.md).
  void setElevation(double elevation);
  double elevation() const { return elevation_; }
  /// Temperatures of the parts (K): actuator natural lengths, actuator-joint radii, sensor
  /// mount radii and bar readings follow (params().thermal). Non-finite values are ignored.
  void setTemperatures(const Temperatures& t);
  const Temperatures& temperatures() const { return temperatures_; }
  /// External wrench on the payload, base frame: [force on the COM (N); torque about the COM
  /// (N m)], held until changed (zero-order hold over step()).
  void setDisturbance(const Vector6d& wrench);
  const Vector6d& disturbance() const { return disturbance_; }
  /// m, the thermal growth of each actuator's natural length (the encoders do not see it).
  const Vector6d& actuatorGrowth() const { return growth_; }
  /// The leg sets as they are now (thermally deformed joints).
  const LegSet& actuatorLegs() const { return act_; }
  const LegSet& sensorLegs() const { return sen_; }

  /// Brake on: the motors are locked (motor velocity zero, position held); the command is
  /// ignored while engaged.
  void setBrake(bool engaged);
  bool brake() const { return brake_; }

  /// Sensor sample at the current time (draws noise: not const). Deterministic for a seed.
  SensorReading readSensors();
  /// Motor-side lengths (what a motor encoder would report), quantised.
  Vector6d motorPositions() const;
  /// True joint-to-joint actuator lengths.
  Vector6d actuatorLengths() const;
  /// True sensor lengths, joint to joint (no bar growth, quantisation, noise or error).
  Vector6d trueSensorLengths() const;
  /// Leg forces through the series springs (N, + compression).
  Vector6d legForces() const;
  /// Forces the drives deliver to the motors (after lag, saturation, faults).
  Vector6d driveForces() const;
  Pose truePose() const;
  /// [velocity of the platform origin; angular velocity] (base frame).
  Vector6d trueTwist() const;
  double time() const { return time_; }
  /// Kinetic + spring + gravity potential energy (J), for checks.
  double energy() const;
  /// The leg forces that hold the payload at rest at `pose` (J_a^T f = -gravity wrench).
  Vector6d holdingForces(const Pose& pose) const;

  /// `value`: the offset (m) of Jump, the rms (m) of Noise, the rate (m/s) of Drift. Throws
  /// std::out_of_range for a channel outside 0..5, std::invalid_argument for a bad value.
  void injectSensorFault(int channel, SensorFault fault, double value = 0);
  /// `value`: the force (N) of Saturated (clamped to +-force_limit), the gain (0..1) of Partial.
  void injectActuatorFault(int channel, ActuatorFault fault, double value = 0);
  /// Clears the sensor and actuator faults of one channel (0..5), or of all.
  void clearFaults(int channel);
  void clearFaults();
  SensorFault sensorFault(int channel) const { return sensor_fault_.at(channel); }
  ActuatorFault actuatorFault(int channel) const { return actuator_fault_.at(channel); }

  const PlantParams& params() const { return params_; }
  const Eigen::Vector3d& gravity() const { return gravity_; }
  const Vector6d& systematicErrors() const { return systematic_; }

 private:
  static constexpr int kN = 31;  // com(3) q(4) v(3) w(3) xm(6) vm(6) fm(6)
  using State = Eigen::Matrix<double, kN, 1>;
  State derivative(const State& x, const Vector6d& command) const;
  Pose poseOf(const State& x) const;
  void legState(const State& x, Vector6d& length, Vector6d& rate) const;

  PlantParams params_;
  Eigen::Vector3d gravity_;
  double elevation_ = 0;
  Temperatures temperatures_;
  LegSet act_, sen_;                          // the joints now (thermal growth)
  Vector6d home_lengths_ = Vector6d::Zero();  // actuators at home, nominal (for the growth)
  Vector6d growth_ = Vector6d::Zero();        // m, natural-length growth of each actuator
  Vector6d bar_scale_ = Vector6d::Ones();     // reading / length of each sensor bar
  Vector6d disturbance_ = Vector6d::Zero();
  State x_;
  double time_ = 0;
  bool brake_ = false;
  std::mt19937_64 rng_;
  Vector6d systematic_ = Vector6d::Zero();
  std::array<SensorFault, 6> sensor_fault_{};
  Vector6d stuck_value_ = Vector6d::Zero();
  Vector6d jump_ = Vector6d::Zero();
  std::array<ActuatorFault, 6> actuator_fault_{};
  double faultyDrive(int n, double drive) const;
  Vector6d actuator_value_ = Vector6d::Zero();  // Saturated: force (N); Partial: gain
  Vector6d noise_ = Vector6d::Zero();           // Noise: rms (m)
  Vector6d drift_rate_ = Vector6d::Zero();      // Drift: m/s
  Vector6d drift_start_ = Vector6d::Zero();     // Drift: plant time of the injection
  std::uint64_t sequence_ = 0;
};

}  // namespace hexapod::plant
