#pragma once
// hexapod-bench trajectory's closed loop in one process (trajectory.cpp runs the scenarios):
// the Planner, the decoupled-sensor law and the simulated hexapod stepped in lockstep at 1 kHz,
// plus the finite-difference limit check of the setpoint stream and the sky-like path.
#include "hexapod/config/geometry_config.hpp"
#include "hexapod/control/decoupled.hpp"
#include "hexapod/kinematics/forward.hpp"
#include "hexapod/plant/plant.hpp"
#include "hexapod/tcs/planner.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace hexapod::bench::traj {

namespace tj = hexapod::trajectory;
namespace tcs = hexapod::tcs;

inline constexpr double kDt = 1e-3;

/// The sky-like path: user pose at s since the stream started, from `u0`.
tj::UserPose skyPath(const tj::UserPose& u0, double s);

/// Finite-difference limit check of the setpoint stream (pivot translation and rotation).
struct LimitMonitor {
  tj::MoveLimits limits;
  Eigen::Vector3d pivot;
  int n = 0;
  Pose prev{};
  Eigen::Vector3d v_prev = Eigen::Vector3d::Zero(), a_prev = v_prev, w_prev = v_prev,
                  al_prev = v_prev;
  int violations = 0;
  double ratio[6] = {0, 0, 0, 0, 0, 0};  // max |x| / limit: v, a, j, w, alpha, jerk_r

  void add(const Pose& p);

 private:
  void check(const Eigen::Vector3d& v, const Eigen::Vector3d& a, const Eigen::Vector3d& j,
             const Eigen::Vector3d& w, const Eigen::Vector3d& al, const Eigen::Vector3d& jr,
             const Pose& p);
};

/// The law's parameters for this plant; `model` is the identified actuator (friction
/// feed-forward scaled by `ff_scale`, 0: off).
control::DecoupledParams lawParams(const HexapodGeometry& g, const plant::Plant& sim,
                                   const plant::ActuatorParams& model, double ff_scale);

struct Sim {
  Sim(const tcs::PlannerConfig& pc, const plant::PlantParams& pp, const HexapodGeometry& g,
      const plant::ActuatorParams& model, double ff_scale)
      : planner(pc),
        plant(pp),
        law(lawParams(g, plant, model, ff_scale)),
        fk(g.sensors, g.workspace),
        sensors(g.sensors) {}
  tcs::Planner planner;
  plant::Plant plant;
  control::DecoupledController law;
  ForwardKinematics fk;
  SensorGeometry sensors;
  Pose estimate;
  double t = 0;
  bool law_enabled = false;
  std::uint64_t next_id = 1;
  tcs::SetpointOut last;
  std::vector<tcs::Ack> acks;

  /// One control period: sensors -> FK -> planner -> law -> plant.
  void step();
  /// A command to the planner; its first ack.
  tcs::Ack send(tcs::Command c);
  /// The final ack (not accepted / in progress) of command `id`, if any yet.
  std::optional<tcs::Ack> final(std::uint64_t id) const;
};

}  // namespace hexapod::bench::traj
