#pragma once
// Motion limits (design paper section 3.2): leg strokes, joint angles and leg-to-leg
// clearance, for both leg sets (actuators and sensors) and between them.
#include "hexapod/design/model.hpp"

#include <optional>
#include <string>
#include <vector>

namespace hexapod::design {

/// Shortest distance between segments [p0, p1] and [q0, q1] (m).
double segmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                       const Eigen::Vector3d& q0, const Eigen::Vector3d& q1);

enum class LimitKind { StrokeMin, StrokeMax, BaseJointAngle, PlatformJointAngle, Clearance };
const char* limitKindName(LimitKind k);

/// The first limit a pose violates.
struct Violation {
  LimitKind kind = LimitKind::StrokeMin;
  std::string set;               ///< "actuator" / "sensor"
  int leg = 0;                   ///< 1-based
  std::string other_set;         ///< Clearance only
  int other_leg = 0;             ///< Clearance only, 1-based
  double value = 0;              ///< length (m), angle (rad) or distance (m)
  double bound = 0;              ///< the limit it crossed
  std::string describe() const;  ///< e.g. "actuator 3 length at max 1.4245 m"
};

/// Checks poses against every limit of a DesignModel. Leg pairs are all actuator pairs, all
/// sensor pairs and every actuator-sensor pair; each leg is a cylinder of its leg_diameter
/// from joint to joint. A pair already closer than the sum of its radii AT HOME (e.g.
/// crossed sensor pairs whose centre lines meet) cannot be a motion limit of this model:
/// it is excluded from the clearance check and listed in warnings() — the real design must
/// offset those legs.
class Feasibility {
 public:
  explicit Feasibility(const DesignModel& model);
  /// The first violated limit at `pose`, or none.
  std::optional<Violation> check(const Pose& pose) const;
  /// Smallest clearance margin (distance - sum of radii, m) over the checked pairs at pose.
  double clearanceMargin(const Pose& pose) const;
  const std::vector<std::string>& warnings() const { return warnings_; }
  const DesignModel& model() const { return model_; }

 private:
  struct Pair {
    int set_a, leg_a, set_b, leg_b;  // set 0 actuators, 1 sensors; legs 0-based
    double radii;
  };
  DesignModel model_;
  std::vector<Pair> pairs_;
  std::vector<std::string> warnings_;
};

}  // namespace hexapod::design
