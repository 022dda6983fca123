#pragma once
// Look-up compensation as data (the practice of telescope hexapods such as Rubin's): per
// user-frame axis a polynomial in the telescope's elevation and in a temperature, added to
// every TCS demand. While the camera exposes the applied offset is frozen (no step during an
// exposure); afterwards it blends back to the live model over catch_up_time with a smooth
// (C1) weight, starting from the frozen value, so nothing steps. Switching it on or off does
// not move the hexapod: the applied offset is held until the next demand, from which it
// blends to the new target (the model, or zero). Allocation-free after construction.
#include "hexapod/kinematics/types.hpp"

#include <array>

namespace hexapod::tcs {

inline constexpr int kCompensationTerms = 5;  ///< polynomial degree <= 4

/// One axis: sum_i elevation[i] e^i + sum_{j>=1} temperature[j] (T - T_ref)^j (e in rad). The
/// unit is the axis's (m for x, y, z; rad for rx, ry, rz); temperature[0] is unused (0).
struct CompensationAxis {
  std::array<double, kCompensationTerms> elevation{};
  std::array<double, kCompensationTerms> temperature{};
};

struct CompensationParams {
  /// x, y, z (m), rx, ry, rz (rad): the user frame's axes (trajectory::UserPose).
  std::array<CompensationAxis, 6> axes{};
  double reference_temperature = 293.15;  ///< K
  double catch_up_time = 2.0;             ///< s, blend after an exposure / a switch (> 0)
  bool enabled = true;                    ///< at start-up
};

/// Throws std::invalid_argument naming the field.
void validate(const CompensationParams& p);

class Compensation {
 public:
  explicit Compensation(const CompensationParams& p);

  /// The model's offset at an elevation (rad) and temperature (K): [x y z (m); rx ry rz (rad)].
  Vector6d model(double elevation, double temperature) const noexcept;

  /// One planner cycle: the offset to add to the demand now. `exposing`: hold it.
  const Vector6d& update(double now, double elevation, double temperature, bool exposing) noexcept;
  /// Switch on / off: takes effect (as a blend) at the next demand(), not before.
  void setEnabled(bool on) noexcept;
  /// A new TCS demand arrived: a pending switch starts blending.
  void demand() noexcept { switch_pending_ = false; }
  /// Before the first update(): start from a zero offset held until the next demand() (then
  /// blend), instead of applying the model at once. No-op once started.
  void startHeld() noexcept {
    if (started_) return;
    started_ = true;
    switch_pending_ = true;
  }

  const Vector6d& applied() const noexcept { return applied_; }
  bool enabled() const noexcept { return enabled_; }
  /// Held this cycle (exposing, or a switch waiting for a demand).
  bool frozen() const noexcept { return frozen_; }
  /// Blending from a held value to the target this cycle.
  bool catchingUp() const noexcept { return blending_; }
  const CompensationParams& params() const noexcept { return params_; }

 private:
  CompensationParams params_;
  bool enabled_;
  bool switch_pending_ = false;
  bool frozen_ = false;
  bool was_frozen_ = false;
  bool blending_ = false;
  bool started_ = false;
  double blend_start_ = 0;
  Vector6d held_ = Vector6d::Zero();
  Vector6d applied_ = Vector6d::Zero();
};

}  // namespace hexapod::tcs
