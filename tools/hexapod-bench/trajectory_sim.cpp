#include "trajectory_sim.hpp"

#include "hexapod/kinematics/inverse.hpp"

#include <algorithm>
#include <cmath>
#include <ranges>
#include <stdexcept>

namespace hexapod::bench::traj {

tj::UserPose skyPath(const tj::UserPose& u0, double s) {
  const double w = 2 * M_PI;
  tj::UserPose u = u0;
  u.translation += Eigen::Vector3d(3e-3 * std::sin(w * s / 60), 2e-3 * (1 - std::cos(w * s / 40)),
                                   1e-3 * std::sin(w * s / 30));
  u.rotation += Eigen::Vector3d(1e-4 * std::sin(w * s / 50), 1e-4 * (1 - std::cos(w * s / 45)),
                                5e-5 * std::sin(w * s / 35));
  return u;
}

void LimitMonitor::add(const Pose& p) {
  if (n > 0) {
    const Eigen::Vector3d v = (p.toBase(pivot) - prev.toBase(pivot)) / kDt;
    const Eigen::Vector3d w = difference(p, prev).tail<3>() / kDt;
    if (n > 1) {
      const Eigen::Vector3d a = (v - v_prev) / kDt, al = (w - w_prev) / kDt;
      if (n > 2) check(v, a, (a - a_prev) / kDt, w, al, (al - al_prev) / kDt, p);
      a_prev = a;
      al_prev = al;
    }
    v_prev = v;
    w_prev = w;
  }
  prev = p;
  ++n;
}

void LimitMonitor::check(const Eigen::Vector3d& v, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& j, const Eigen::Vector3d& w,
                         const Eigen::Vector3d& al, const Eigen::Vector3d& jr, const Pose& p) {
  const double m = std::max(1.0, p.toBase(pivot).cwiseAbs().maxCoeff());
  const double ulp = std::nextafter(m, 2 * m) - m;
  const double floor_[3] = {2 * ulp / kDt, 4 * ulp / (kDt * kDt), 8 * ulp / (kDt * kDt * kDt)};
  const double value[6] = {v.norm(), a.norm(), j.norm(), w.norm(), al.norm(), jr.norm()};
  const double lim[6] = {limits.translation.velocity,  limits.translation.acceleration,
                         limits.translation.jerk,      limits.rotation.velocity,
                         limits.rotation.acceleration, limits.rotation.jerk};
  bool bad = false;
  for (int i = 0; i < 6; ++i) {
    ratio[i] = std::max(ratio[i], value[i] / lim[i]);
    if (value[i] > lim[i] * (1 + 1e-9) + floor_[i % 3]) bad = true;
  }
  violations += bad ? 1 : 0;
}

void Sim::step() {
  const plant::SensorReading r = plant.readSensors();
  const FkResult e = fk.solve(r.lengths, estimate, false);
  const bool valid = e.ok() && r.allOk();
  if (valid) estimate = e.pose();
  tcs::PlannerInputs in;
  in.time = t;
  if (valid) in.estimate = estimate;
  in.controller_fault = law.state() == control::ControllerState::Fault;
  in.controller_text = in.controller_fault ? control::toString(law.fault()) : "";
  last = planner.step(in);
  for (auto& a : planner.takeAcks()) acks.push_back(a);
  planner.takeEvents();
  if (last.enable && !law_enabled) law_enabled = law.enable();
  if (!last.enable && law_enabled) {
    law.disable();
    law_enabled = false;
  }
  control::DecoupledInput ci;
  ci.now = ci.sensor_time = ci.setpoint_time = t;
  ci.measured_lengths = r.lengths;
  ci.sensors_ok = r.allOk();
  ci.pose = estimate;
  ci.pose_valid = valid;
  ci.desired_lengths = legLengths(sensors.legs, last.sample.pose);
  ci.desired_rates = lengthJacobian(sensors.legs, last.sample.pose) * last.sample.velocity;
  ci.desired_acceleration = last.sample.acceleration;
  const control::ActuatorCommand cmd = law.update(ci);
  plant.setBrake(cmd.mode == control::ActuatorMode::Brake);
  plant.step(cmd.force, kDt);
  t += kDt;
}

tcs::Ack Sim::send(tcs::Command c) {
  c.id = next_id++;
  c.sender = "hexapod-bench";
  planner.command(c, t);
  auto a = planner.takeAcks();
  if (a.empty()) throw std::runtime_error("no ack");
  for (auto& x : a) acks.push_back(x);
  return a.front();
}

std::optional<tcs::Ack> Sim::final(std::uint64_t id) const {
  for (const tcs::Ack& a : std::views::reverse(acks))
    if (a.command_id == id && a.result != tcs::AckResult::Accepted &&
        a.result != tcs::AckResult::InProgress)
      return a;
  return std::nullopt;
}

control::DecoupledParams lawParams(const HexapodGeometry& g, const plant::Plant& sim,
                                   const plant::ActuatorParams& model, double ff_scale) {
  const double force_limit = model.force_limit;
  control::DecoupledParams dp;
  dp.sensors = g.sensors.legs;
  dp.actuators = g.actuators;
  dp.payload = g.payload;
  dp.gravity = sim.gravity();
  dp.inertia_weighting = true;  // as hexapod-bench closed-loop: PID outputs are accelerations
  dp.pid = control::pidFromBandwidth(100.0, 20.0, 10.0);
  dp.force_limit.setConstant(force_limit);
  dp.max_following_error = 2e-3;
  dp.sensor_timeout = dp.setpoint_timeout = 2 * kDt;
  // The identified drive-train friction (here: the plant's, scaled to mimic a wrong model).
  dp.friction_feed_forward.enabled = ff_scale > 0;
  dp.friction_feed_forward.viscous = ff_scale * model.viscous_friction;
  dp.friction_feed_forward.coulomb = ff_scale * model.coulomb_friction;
  dp.friction_feed_forward.coulomb_velocity = model.coulomb_velocity;
  dp.friction_feed_forward.reflected_mass = ff_scale * model.reflected_mass;
  return dp;
}

}  // namespace hexapod::bench::traj
