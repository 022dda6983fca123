#pragma once
// Six independent PID loops, one per (virtual or real) actuator channel.
// Pinocchio style: Pid6Params is fixed after construction; Pid6State is the preallocated
// workspace; update() allocates nothing and throws nothing.
#include "hexapod/kinematics/types.hpp"

#include <cstdint>

namespace hexapod::control {

enum class AntiWindup {
  Conditional,      ///< integrate only while the output is unsaturated or the error unwinds it
  BackCalculation,  ///< integrate always; feed (saturated - unsaturated) back with gain 1/Tt
};

/// Gains and limits of the six channels. Units follow the channel: for the decoupled law the
/// error is a sensor length (m) and the output a virtual force (N): kp N/m, ki N/(m s),
/// kd N s/m. The derivative acts on the (filtered) measurement rate, never on the error, so a
/// setpoint step gives no derivative kick; a desired rate may be passed as feed-forward.
struct Pid6Params {
  Vector6d kp = Vector6d::Zero();
  Vector6d ki = Vector6d::Zero();
  Vector6d kd = Vector6d::Zero();
  Vector6d output_limit = Vector6d::Constant(1e4);  ///< |u| <= limit per channel
  /// |integral term| <= limit per channel (output units); default: the output limit.
  Vector6d integral_limit = Vector6d::Constant(1e4);
  double derivative_time_constant = 1e-3;  ///< s, first-order low pass on the measured rate
  AntiWindup anti_windup = AntiWindup::BackCalculation;
  double tracking_time = 0.05;  ///< s, Tt of back-calculation
  double dt_min = 1e-4;         ///< s, dt is clamped to [dt_min, dt_max]
  double dt_max = 5e-3;         ///< s
};

/// Throws std::invalid_argument naming the field if a parameter is out of range.
void validate(const Pid6Params& p);

/// The same gains on all six channels with a double PI zero: C(s) = kd (s + zero)^2 / s, i.e.
/// kp = 2 zero kd, ki = zero^2 kd; integral limit = half the output limit; derivative filter
/// 1 ms; back-calculation with Tt = 50 ms. For a unit-mass loop (inertia-weighted decoupled
/// law) kd is the crossover in rad/s. Starting values: docs/control.md.
Pid6Params pidFromBandwidth(double kd, double zero, double output_limit);

struct Pid6State {
  Vector6d integral = Vector6d::Zero();  ///< integral term (output units)
  Vector6d rate = Vector6d::Zero();      ///< filtered measurement rate
  Vector6d last_measurement = Vector6d::Zero();
  Vector6d p_term = Vector6d::Zero(), d_term = Vector6d::Zero();
  Vector6d output = Vector6d::Zero();  ///< last (saturated) output
  std::uint8_t saturated = 0;          ///< bit n: channel n was at its limit
  bool initialised = false;            ///< false: the next update seeds the rate filter
};

class Pid6 {
 public:
  explicit Pid6(const Pid6Params& params);  ///< validates (throws std::invalid_argument)

  /// One step. error = desired - measured is formed inside. `freeze_integrator` stops
  /// integration this step (e.g. a limit downstream was hit). Returns false and leaves the
  /// state untouched when an input is not finite. dt is clamped to [dt_min, dt_max].
  bool update(const Vector6d& desired, const Vector6d& measured, const Vector6d& desired_rate,
              double dt, bool freeze_integrator = false) noexcept;

  /// Clears integrators and the derivative filter; the next update re-seeds it.
  void reset() noexcept;

  const Vector6d& output() const noexcept { return state_.output; }
  const Pid6State& state() const noexcept { return state_; }
  const Pid6Params& params() const noexcept { return params_; }

 private:
  Pid6Params params_;
  Pid6State state_;
};

}  // namespace hexapod::control
