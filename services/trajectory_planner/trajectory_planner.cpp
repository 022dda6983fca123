#include "trajectory_planner.hpp"

#include "hexapod/kinematics/inverse.hpp"
#include "trajectory_planner.pb.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>

namespace hexapod::services {

namespace {
Pose poseOf(const msg::PlatformPose& p) {
  Pose out;
  out.position = Eigen::Vector3d(p.position_m()[0], p.position_m()[1], p.position_m()[2]);
  out.rotation = Eigen::Quaterniond(p.quaternion()[0], p.quaternion()[1], p.quaternion()[2], p.quaternion()[3]);
  return out;
}
void toMsg(const Pose& p, msg::PlatformPose& out) {
  const Pose c = p.canonical();
  out.position_m({c.position.x(), c.position.y(), c.position.z()});
  out.quaternion({c.rotation.w(), c.rotation.x(), c.rotation.y(), c.rotation.z()});
}
bool finite3(const std::array<double, 3>& a) { return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]); }
}  // namespace

TrajectoryPlannerParams loadTrajectoryPlannerConfig(const dds::ServiceArgs& args, dds::ServiceContext& ctx) {
  auto f = loadTextProtoFile<config::TrajectoryPlannerConfig>(args.config_file);
  const auto& m = f.message;
  const auto& w = f.where;
  ctx = dds::resolveContext("trajectory_planner", args, m.common(), w);
  w.check(!m.geometry_file().empty(), "geometry_file", "missing");
  TrajectoryPlannerParams p;
  p.geometry = loadGeometry(dds::resolvePath(args.config_file, m.geometry_file()));
  p.rate_hz = m.rate_hz() == 0 ? 1000 : m.rate_hz();
  w.check(p.rate_hz >= 10 && p.rate_hz <= 10000, "rate_hz", "must be within 10..10000 Hz");
  auto limits = [&](const config::ProfileLimits& l, const std::string& name, trajectory::Limits& out) {
    w.check(l.velocity() > 0, name + ".velocity", "must be > 0");
    w.check(l.acceleration() > 0, name + ".acceleration", "must be > 0");
    w.check(l.jerk() > 0, name + ".jerk", "must be > 0");
    out = {l.velocity(), l.acceleration(), l.jerk()};
  };
  limits(m.translation(), "translation", p.limits.translation);
  limits(m.rotation(), "rotation", p.limits.rotation);
  const auto& ws = p.geometry.workspace;
  p.max_translation_m = m.max_translation_m() > 0 ? m.max_translation_m() : ws.translation_half_range.minCoeff();
  p.max_rotation_rad = m.max_rotation_rad() > 0 ? m.max_rotation_rad() : ws.max_rotation;
  w.check(p.max_translation_m <= ws.translation_half_range.minCoeff() + 1e-12, "max_translation_m",
          "exceeds the geometry's workspace");
  w.check(p.max_rotation_rad <= ws.max_rotation + 1e-12, "max_rotation_rad", "exceeds the geometry's workspace");
  return p;
}

TrajectoryPlanner::TrajectoryPlanner(dds::Node& node, const dds::ServiceContext& ctx,
                                     const TrajectoryPlannerParams& params)
    : params_(params),
      clock_(ctx.clock),
      health_(node, ctx.name, ctx.heartbeat_hz),
      cmd_in_(node.reader<msg::HexapodCommand>(dds::topic::kHexapodCommand, dds::qos::kCommand,
                                            [this](const msg::HexapodCommand& c, const dds::fdds::SampleInfo&) {
                                              std::lock_guard<std::mutex> l(cmd_mutex_);
                                              commands_.push_back(c);
                                            })),
      state_in_(node.reader<msg::PlatformState>(dds::topic::kPlatformState, dds::qos::kLoop,
                                                [this](const msg::PlatformState& s, const dds::fdds::SampleInfo&) { state_box_.put(s); })),
      // The sensor samples are this planner's clock in lockstep only (not needed otherwise).
      sensor_in_(ctx.clock != dds::ClockMode::Lockstep
                     ? nullptr
                     : node.reader<msg::SensorLengths>(dds::topic::kSensorLengths, dds::qos::kLoop,
                                                       [this](const msg::SensorLengths& s, const dds::fdds::SampleInfo&) { sensor_box_.put(s); })),
      // The controller's state from its Health (10 Hz and at once on every change).
      health_in_(node.reader<msg::Health>(dds::topic::kHealth, dds::qos::kHealth,
                                          [this](const msg::Health& h, const dds::fdds::SampleInfo&) {
                                            if (h.service().to_string() == "controller") controller_box_.put(h);
                                          })),
      setpoint_out_(node.writer<msg::Setpoint>(dds::topic::kSetpoint, dds::qos::kLoop)),
      ack_out_(node.writer<msg::CommandAck>(dds::topic::kCommandAck, dds::qos::kCommand)),
      target_(params.geometry.home) {
  spdlog::info("trajectory_planner: {} clock, {} Hz, limits {} m/s {} m/s^2 {} m/s^3, {} rad/s",
               dds::toString(clock_), params.rate_hz, params.limits.translation.velocity,
               params.limits.translation.acceleration, params.limits.translation.jerk, params.limits.rotation.velocity);
  health_.set(msg::STATE_DISABLED, 0, "disabled");
}

void TrajectoryPlanner::stop() {
  stop_.request();
  sensor_box_.interrupt();
}

void TrajectoryPlanner::ack(const msg::HexapodCommand& c, msg::AckResult r, const std::string& reason) {
  msg::CommandAck a;
  a.command_id(c.command_id());
  a.sender(c.sender());
  a.result(r);
  a.reason(reason.substr(0, 160));
  ack_out_->write(a);
  if (r == msg::ACK_REJECTED || r == msg::ACK_FAILED)
    spdlog::warn("command {} from {}: {} {}", c.command_id(), c.sender().to_string(),
                 r == msg::ACK_REJECTED ? "rejected" : "failed", reason);
}

std::optional<Pose> TrajectoryPlanner::estimatedPose() const {
  msg::PlatformState s;
  std::chrono::steady_clock::duration age{};
  if (!state_box_.latest(s, &age) || !s.valid() || age > std::chrono::milliseconds(100)) return std::nullopt;
  return poseOf(s.pose());
}

bool TrajectoryPlanner::startMove(const msg::HexapodCommand& c, const Pose& goal, double t, std::string& why) {
  const Vector6d d = difference(goal, params_.geometry.home);
  // Workspace: the pivot translation and the rotation from home.
  const Eigen::Vector3d pivot_home = params_.geometry.home.toBase(params_.geometry.pivot);
  const Eigen::Vector3d dp = goal.toBase(params_.geometry.pivot) - pivot_home;
  char buf[160];
  for (int i = 0; i < 3; ++i)
    if (std::abs(dp(i)) > params_.max_translation_m) {
      std::snprintf(buf, sizeof buf, "outside the workspace: pivot %c offset %.4f m exceeds +-%.4f m", "xyz"[i], dp(i),
                    params_.max_translation_m);
      why = buf;
      return false;
    }
  const double angle = d.tail<3>().norm();
  if (angle > params_.max_rotation_rad) {
    std::snprintf(buf, sizeof buf, "outside the workspace: rotation %.4f rad exceeds %.4f rad", angle, params_.max_rotation_rad);
    why = buf;
    return false;
  }
  try {
    move_.emplace(target_, goal, params_.geometry.pivot, params_.limits);
  } catch (const std::exception& e) {
    why = std::string("cannot plan the move: ") + e.what();
    return false;
  }
  move_t0_ = t;
  move_cmd_ = c;
  move_id_ = c.command_id();
  spdlog::info("move {}: {:.3f} s", c.command_id(), move_->duration());
  return true;
}

void TrajectoryPlanner::handle(const msg::HexapodCommand& c, double t) {
  const auto& home = params_.geometry.home;
  const auto& pivot = params_.geometry.pivot;
  switch (c.kind()) {
    case msg::CMD_ENABLE: {
      const auto est = estimatedPose();
      if (!est) return ack(c, msg::ACK_REJECTED, "no valid pose estimate: cannot enable (see state_estimator health)");
      target_ = *est;  // hold where the platform is: no jump
      move_.reset();
      enabled_ = true;
      ticks_since_enable_ = 0;
      return ack(c, msg::ACK_COMPLETED);
    }
    case msg::CMD_DISABLE:
      if (move_) ack(move_cmd_, msg::ACK_FAILED, "disabled during the move");
      move_.reset();
      enabled_ = false;
      return ack(c, msg::ACK_COMPLETED);
    case msg::CMD_STOP:
      if (move_) {
        target_ = move_->sample(t - move_t0_).pose;
        ack(move_cmd_, msg::ACK_FAILED, "stopped");
        move_.reset();
      }
      return ack(c, msg::ACK_COMPLETED);
    case msg::CMD_MOVE_ABSOLUTE:
    case msg::CMD_MOVE_RELATIVE:
    case msg::CMD_HOME: {
      if (!enabled_) return ack(c, msg::ACK_REJECTED, "not enabled");
      if (move_) return ack(c, msg::ACK_REJECTED, "busy: a move is in progress");
      if (!finite3(c.target().translation_m()) || !finite3(c.target().rotation_rad()))
        return ack(c, msg::ACK_REJECTED, "malformed: non-finite translation or rotation");
      const Eigen::Vector3d tr(c.target().translation_m()[0], c.target().translation_m()[1], c.target().translation_m()[2]);
      const Eigen::Quaterniond q = fromFixedXYZ({c.target().rotation_rad()[0], c.target().rotation_rad()[1], c.target().rotation_rad()[2]});
      Pose goal = home;
      if (c.kind() == msg::CMD_MOVE_ABSOLUTE) {
        goal = poseFromPivotMotion(home, pivot, tr, q);
      } else if (c.kind() == msg::CMD_MOVE_RELATIVE) {
        goal = rotateAboutPivot(target_, q, pivot);
        goal.position += tr;
      }
      std::string why;
      if (!startMove(c, goal, t, why)) return ack(c, msg::ACK_REJECTED, why);
      return ack(c, msg::ACK_ACCEPTED);
    }
  }
  ack(c, msg::ACK_REJECTED, "unknown command kind");
}

void TrajectoryPlanner::tick(double t, const msg::SampleHeader& source) {
  std::deque<msg::HexapodCommand> todo;
  {
    std::lock_guard<std::mutex> l(cmd_mutex_);
    todo.swap(commands_);
  }
  for (const auto& c : todo) handle(c, t);

  // A controller fault disables the planner (it must be enabled again, which clears it).
  // Grace of 50 ticks after enable: the controller must first see the enable edge.
  msg::Health ch;
  if (enabled_ && ++ticks_since_enable_ > 50 && controller_box_.latest(ch) && ch.state() == msg::STATE_FAULT) {
    spdlog::warn("controller fault {} ({}): planner disabled", ch.error_code(), ch.text().to_string());
    if (move_) ack(move_cmd_, msg::ACK_FAILED, "controller fault: " + ch.text().to_string());
    move_.reset();
    enabled_ = false;
  }

  Pose pose = target_;
  Vector6d twist = Vector6d::Zero();
  if (move_) {
    const auto s = move_->sample(t - move_t0_);
    pose = s.pose;
    twist = s.velocity;
    if (s.done) {
      target_ = move_->goal();
      ack(move_cmd_, msg::ACK_COMPLETED);
      spdlog::info("move {} completed", move_id_);
      move_.reset();
    }
  }
  if (!enabled_) {
    if (const auto est = estimatedPose()) pose = target_ = *est;  // follow the platform while disabled
  }
  const auto& sensors = params_.geometry.sensors.legs;
  const Vector6d L = legLengths(sensors, pose);
  const Vector6d Ldot = lengthJacobian(sensors, pose) * twist;
  sp_.header().source_seq(source.source_seq());
  sp_.header().source_time_ns(source.source_time_ns());
  sp_.enable(enabled_);
  toMsg(pose, sp_.pose());
  for (int n = 0; n < 6; ++n) {
    sp_.sensor_lengths_m()[n] = L(n);
    sp_.sensor_velocity_mps()[n] = Ldot(n);
  }
  sp_.move_id(move_ ? move_id_ : 0);
  sp_.in_motion(move_.has_value());
  setpoint_out_->write(sp_);
  health_.cycle();
  health_.set(enabled_ ? msg::STATE_ENABLED : msg::STATE_DISABLED, 0, move_ ? "moving" : (enabled_ ? "holding" : "disabled"));
}

void TrajectoryPlanner::run() {
  const double period = 1.0 / params_.rate_hz;
  msg::SensorLengths s;
  if (clock_ == dds::ClockMode::Lockstep) {
    // One setpoint per sensor sample; time = sample sequence x period (simulated time).
    std::uint64_t seen = 0;
    double last_t = 0;
    while (!stop_.requested()) {
      if (!sensor_box_.waitNewer(seen, s, std::chrono::steady_clock::now() + std::chrono::milliseconds(50))) {
        // No sensor samples: keep the setpoint stream alive (the controller checks its age).
        if (!stop_.requested()) tick(last_t, s.header());  // time stands still in lockstep
        continue;
      }
      last_t = static_cast<double>(s.header().source_seq()) * period;
      tick(last_t, s.header());
    }
    return;
  }
  dds::PeriodicClock clock(std::chrono::nanoseconds(static_cast<long long>(1e9 * period)));
  const auto t0 = std::chrono::steady_clock::now();
  while (!stop_.requested()) {
    clock.wait();
    msg::SampleHeader h;  // no sensor sample behind a real-time setpoint
    h.source_time_ns(dds::wallNs());
    tick(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), h);
  }
}

}  // namespace hexapod::services
