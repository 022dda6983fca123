#include "trajectory_planner.hpp"

#include "messages.hpp"

#include "hexapod/dds/pose_msg.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace hexapod::services {

namespace tcs = hexapod::tcs;

namespace {
constexpr double kClockOffset =
    1.0;  // s: the planner clock starts here, so no deadline maps to <= 0
}

TrajectoryPlanner::TrajectoryPlanner(dds::Node& node, const dds::ServiceContext& ctx,
                                     const TrajectoryPlannerParams& params)
    : params_(params),
      clock_(ctx.clock),
      health_(node, ctx.name, ctx.heartbeat_hz, ctx.clock_offset_warn_s),
      cycle_(params.planner),
      node_(node),
      // DDS callbacks only hand data over (with the writer's certificate subject); the loop
      // thread does the work.
      cmd_in_(node.reader<msg::HexapodCommand>(
          dds::topic::kHexapodCommand, dds::qos::kCommand,
          [this](const msg::HexapodCommand& c, const dds::fdds::SampleInfo& info) {
            std::string who = node_.peerSubject(info.sample_identity.writer_guid());
            std::lock_guard<std::mutex> l(in_mutex_);
            if (commands_.size() < 1024) commands_.push_back({c, std::move(who)});
          })),
      track_in_(node.reader<msg::TrackTarget>(
          dds::topic::kTrackTarget, dds::qos::kCommand,
          [this](const msg::TrackTarget& s, const dds::fdds::SampleInfo& info) {
            std::string who = node_.peerSubject(info.sample_identity.writer_guid());
            std::lock_guard<std::mutex> l(in_mutex_);
            if (tracks_.size() < 1024) tracks_.push_back({s, std::move(who)});
          })),
      state_in_(node.reader<msg::PlatformState>(
          dds::topic::kPlatformState, dds::qos::kLoop,
          [this](const msg::PlatformState& s, const dds::fdds::SampleInfo&) {
            state_box_.put(s);
          })),
      // The sensor samples are this planner's clock in lockstep only (not needed otherwise).
      sensor_in_(ctx.clock != dds::ClockMode::Lockstep
                     ? nullptr
                     : node.reader<msg::SensorLengths>(
                           dds::topic::kSensorLengths, dds::qos::kLoop,
                           [this](const msg::SensorLengths& s, const dds::fdds::SampleInfo&) {
                             sensor_box_.put(s);
                           })),
      // The controller's state from its Health (10 Hz and at once on every change).
      health_in_(
          node.reader<msg::Health>(dds::topic::healthTopic("controller"), dds::qos::kHealth,
                                   [this](const msg::Health& h, const dds::fdds::SampleInfo&) {
                                     if (std::strcmp(h.service().c_str(), "controller") == 0)
                                       controller_box_.put(h);
                                   })),
      telescope_in_(node.reader<msg::TelescopeState>(
          dds::topic::kTelescopeState, dds::qos::kTelescope,
          [this](const msg::TelescopeState& s, const dds::fdds::SampleInfo&) {
            telescope_box_.put(s);
          })),
      setpoint_out_(node.writer<msg::Setpoint>(dds::topic::kSetpoint, dds::qos::kLoop)),
      ack_out_(node.writer<msg::CommandAck>(dds::topic::kCommandAck, dds::qos::kCommand)),
      status_out_(node.writer<msg::HexapodStatus>(dds::topic::kHexapodStatus, dds::qos::kStatus)),
      event_out_(node.writer<msg::HexapodEvent>(dds::topic::kHexapodEvent, dds::qos::kEvent)) {
  const auto& l = params.planner.initial_limits.motion;
  spdlog::info(
      "trajectory_planner: {} clock, {} Hz, status {} Hz, limits {} m/s {} m/s^2 {} m/s^3, {} "
      "rad/s, on new move {}",
      dds::toString(clock_), params.rate_hz, params.status_rate_hz, l.translation.velocity,
      l.translation.acceleration, l.translation.jerk, l.rotation.velocity,
      params.planner.on_new_move == tcs::OnNewMove::Blend ? "BLEND" : "REJECT");
  if (params.planner.compensation)
    spdlog::info(
        "trajectory_planner: look-up compensation configured, {} at start-up (catch-up {} s), "
        "from hexapod/TelescopeState",
        params.planner.compensation->enabled ? "on" : "off",
        params.planner.compensation->catch_up_time);
  else
    spdlog::info("trajectory_planner: no look-up compensation configured");
  if (node.secure()) {
    std::string list;
    for (const auto& n : params.commanders) list += (list.empty() ? "" : ", ") + n;
    spdlog::info("commands taken from the authenticated identities CN={} only", list);
  } else {
    spdlog::warn(
        "plain DDS: commands are taken from ANY participant, named by the `sender` they claim");
  }
  health_.set(msg::STATE_DISABLED, msg::REASON_NONE, 0, "disabled");
  publishStatus();  // late joiners see a status before the loop runs
}

std::string commonName(const std::string& subject) {
  std::size_t at = 0;
  while (at < subject.size()) {
    const std::size_t end = subject.find(',', at);
    const std::string part =
        subject.substr(at, end == std::string::npos ? std::string::npos : end - at);
    if (part.rfind("CN=", 0) == 0) return part.substr(3);
    if (end == std::string::npos) break;
    at = end + 1;
  }
  return {};
}

bool TrajectoryPlanner::mayCommand(const std::string& identity) const {
  if (!node_.secure()) return true;  // plain DDS: no identity to judge (warned at start)
  const std::string cn = commonName(identity);
  return !cn.empty() && std::find(params_.commanders.begin(), params_.commanders.end(), cn) !=
                            params_.commanders.end();
}

bool TrajectoryPlanner::refuseUnauthorized(const Identified<msg::HexapodCommand>& c) {
  if (mayCommand(c.identity)) return false;
  msg::CommandAck m;
  m.command_id(c.sample.command_id());
  m.sender(c.sample.sender());
  m.result(msg::ACK_UNAUTHORIZED);
  const std::string who = c.identity.empty() ? "an unknown identity" : c.identity;
  m.reason((who + " may not command the hexapod (trajectory_planner commanders)").substr(0, 255));
  m.identity(c.identity.substr(0, 128));
  m.publish_time_ns(dds::wallNs());
  ack_out_->write(m);
  spdlog::warn("command {} from {} (sender '{}'): UNAUTHORIZED, refused", c.sample.command_id(),
               who, c.sample.sender().to_string());
  return true;
}

std::string TrajectoryPlanner::identityOfAck(const std::string& sender, std::uint64_t id) const {
  for (auto it = identities_.rbegin(); it != identities_.rend(); ++it)
    if (it->first.second == id && it->first.first == sender) return it->second;
  return {};
}

void TrajectoryPlanner::stop() {
  stop_.request();
  sensor_box_.interrupt();
}

double TrajectoryPlanner::toPlanner(std::uint64_t wall_ns, double t_now,
                                    std::uint64_t wall_now) const {
  return t_now + 1e-9 * static_cast<double>(static_cast<std::int64_t>(wall_ns - wall_now));
}

tcs::PlannerInputs TrajectoryPlanner::inputs(double t) {
  tcs::PlannerInputs in;
  in.time = t;
  msg::PlatformState s;
  std::chrono::steady_clock::duration age{};
  const bool have_state = state_box_.latest(s, &age);
  if (have_state) {
    last_state_header_ = s.header();
    if (s.valid() && std::chrono::duration<double>(age).count() <= params_.estimate_max_age)
      in.estimate = dds::toPose(s.pose());
  }
  // The lost-tracker rule in real time only: in lockstep the sensor samples pace this loop.
  if (clock_ != dds::ClockMode::Lockstep)
    in.estimate_age = have_state ? std::chrono::duration<double>(age).count() : INFINITY;
  // The telescope: a new sample goes to the compensation; the last one is kept otherwise.
  if (telescope_box_.count() != telescope_seen_ &&
      telescope_box_.waitNewer(telescope_seen_, telescope_,
                               std::chrono::steady_clock::time_point{}))
    in.telescope = tcs::TelescopeInput{telescope_.elevation_rad(),
                                       telescope_.structure_temperature_k(), telescope_.exposing()};
  {
    msg::TelescopeState last;
    std::chrono::steady_clock::duration t_age{};
    const bool stale = telescope_box_.latest(last, &t_age) &&
                       std::chrono::duration<double>(t_age).count() > params_.telescope_timeout;
    if (stale != telescope_stale_) {
      telescope_stale_ = stale;
      if (stale)
        spdlog::warn("no TelescopeState for {:.1f} s: the compensation keeps the last one",
                     params_.telescope_timeout);
      else
        spdlog::info("TelescopeState again");
    }
  }
  msg::Health h;
  if (!controller_box_.latest(h, &age)) {
    in.controller_fault = true;
    in.controller_text = "no controller Health received";
  } else if (std::chrono::duration<double>(age).count() > params_.controller_timeout) {
    in.controller_fault = true;
    in.controller_text = fmt::format("no controller Health for {:.3f} s",
                                     std::chrono::duration<double>(age).count());
  } else if (h.state() == msg::STATE_FAULT) {
    in.controller_fault = true;
    // Text only while the controller reports FAULT (the planner latches it on the first tick).
    in.controller_text = h.text().to_string() + " (" + dds::toString(h.reason()) + ", code " +
                         std::to_string(h.error_code()) + ")";
    // When it arrived on this process's clock, not the controller's stamp (issue 13: no
    // comparison of two processes' clocks).
    in.controller_report_time = t - std::chrono::duration<double>(age).count();
  }
  return in;
}

void TrajectoryPlanner::publishAcks() {
  for (const tcs::Ack& a : cycle_.planner().takeAcks()) {
    msg::CommandAck m = toMsg(a);
    const std::string identity = identityOfAck(a.sender, a.command_id);
    m.identity(identity.substr(0, 128));
    m.publish_time_ns(dds::wallNs());
    ack_out_->write(m);
    // The authenticated identity first; the self-declared sender only as a label.
    const std::string who = identity.empty() ? "unauthenticated" : identity;
    if (a.result == tcs::AckResult::Rejected || a.result == tcs::AckResult::Failed)
      spdlog::warn("command {} from {} (sender '{}'): {}: {}", a.command_id, who, a.sender,
                   tcs::toString(a.result), a.reason);
    else
      spdlog::info("command {} from {} (sender '{}'): {}", a.command_id, who, a.sender,
                   tcs::toString(a.result));
  }
}

void TrajectoryPlanner::publishEvents() {
  auto events = cycle_.planner().takeEvents();
  for (const tcs::Event& e : events) {
    msg::HexapodEvent m = toMsg(e);
    m.seq(++event_seq_);
    m.time_ns(dds::wallNs());
    event_out_->write(m);
    spdlog::info("state {} -> {} (command {}): {}", tcs::toString(e.from), tcs::toString(e.to),
                 e.command_id, e.text);
  }
  if (events.empty()) return;
  const tcs::PlannerState s = cycle_.planner().state();
  const auto faults = cycle_.planner().status().faults;
  if (s == tcs::PlannerState::Fault)
    health_.set(msg::STATE_FAULT, msg::REASON_PLANNER_FAULT, 1,
                faults.empty() ? "fault" : faults.front());
  else
    health_.set(s == tcs::PlannerState::Disabled ? msg::STATE_DISABLED : msg::STATE_ENABLED,
                msg::REASON_NONE, 0, tcs::toString(s));
  publishStatus();  // at once on every state change
}

void TrajectoryPlanner::publishStatus() {
  toMsg(cycle_.planner().status(), status_);
  status_.telescope_received(telescope_seen_ > 0);
  status_.telescope_stale(telescope_stale_);
  status_.telescope_elevation_rad(telescope_.elevation_rad());
  status_.exposing(telescope_.exposing());
  status_.header().source_seq(last_state_header_.source_seq());
  status_.header().source_time_ns(last_state_header_.source_time_ns());
  status_.seq(++status_seq_);
  status_out_->write(status_);
}

void TrajectoryPlanner::tick(double t, const msg::SampleHeader& source) {
  auto& cmds = tick_commands_;
  auto& tracks = tick_tracks_;
  cmds.clear();  // clear() keeps a deque's map and one node: no allocation when swapped back
  tracks.clear();
  {
    std::lock_guard<std::mutex> l(in_mutex_);
    cmds.swap(commands_);
    tracks.swap(tracks_);
  }
  const tcs::PlannerInputs in = inputs(t);
  if (!cmds.empty()) cycle_.beforeCommands(in);
  const std::uint64_t wall = dds::wallNs();
  for (const auto& c : cmds) {
    if (refuseUnauthorized(c)) continue;
    identities_.push_back({{c.sample.sender().to_string(), c.sample.command_id()}, c.identity});
    if (identities_.size() > 256) identities_.pop_front();
    cycle_.planner().command(
        toCommand(c.sample, [&](std::uint64_t ns) { return toPlanner(ns, t, wall); }), t);
  }
  for (const auto& [s, identity] : tracks) {
    if (!mayCommand(identity)) {
      if (++refused_samples_ < 20 || refused_samples_ % 1000 == 0)
        spdlog::warn("track sample {} of stream {} from {} refused ({} so far): UNAUTHORIZED",
                     s.seq(), s.track_id(), identity.empty() ? "an unknown identity" : identity,
                     refused_samples_);
      continue;
    }
    const std::string why =
        cycle_.planner().track(toSample(s, toPlanner(s.target_time_ns(), t, wall)), t);
    if (!why.empty() && (++refused_samples_ < 20 || refused_samples_ % 1000 == 0))
      spdlog::warn("track sample {} of stream {} refused ({} so far): {}", s.seq(), s.track_id(),
                   refused_samples_, why);
  }
  const tcs::CycleOutput& cycle = cycle_.step(in);
  const tcs::SetpointOut& out = cycle.setpoint;
  publishAcks();
  publishEvents();

  const Pose& pose = out.sample.pose;
  sp_.header().source_seq(source.source_seq());
  sp_.header().source_time_ns(source.source_time_ns());
  sp_.enable(out.enable);
  toMsg(pose, sp_.pose());
  for (int n = 0; n < 6; ++n) {
    sp_.sensor_lengths_m()[n] = cycle.sensor_lengths(n);
    sp_.sensor_velocity_mps()[n] = cycle.sensor_velocity(n);
  }
  sp_.move_id(out.command_id);
  sp_.in_motion(out.in_motion);
  setpoint_out_->write(sp_);
  health_.cycle();

  const auto now = std::chrono::steady_clock::now();
  if (now >= next_status_) {
    publishStatus();
    next_status_ =
        now + std::chrono::nanoseconds(static_cast<long long>(1e9 / params_.status_rate_hz));
  }
}

void TrajectoryPlanner::run() {
  const double period = 1.0 / params_.rate_hz;
  msg::SensorLengths s;
  if (clock_ == dds::ClockMode::Lockstep) {
    // One setpoint per sensor sample; time = sample sequence x period (simulated time).
    std::uint64_t seen = 0;
    double last_t = kClockOffset;
    while (!stop_.requested()) {
      health_.alive();  // the systemd watchdog is fed while this loop goes round
      if (!sensor_box_.waitNewer(
              seen, s, std::chrono::steady_clock::now() + std::chrono::milliseconds(50))) {
        // No sensor samples: keep the setpoint stream alive (the controller checks its age).
        if (!stop_.requested()) tick(last_t, s.header());  // time stands still in lockstep
        continue;
      }
      last_t =
          std::max(last_t, kClockOffset + static_cast<double>(s.header().source_seq()) * period);
      tick(last_t, s.header());
    }
    return;
  }
  dds::PeriodicClock clock(std::chrono::nanoseconds(static_cast<long long>(1e9 * period)));
  const auto t0 = std::chrono::steady_clock::now();
  while (!stop_.requested()) {
    health_.alive();  // the systemd watchdog is fed while this loop goes round
    clock.wait();
    msg::SampleHeader h;  // no sensor sample behind a real-time setpoint
    h.source_time_ns(dds::wallNs());
    tick(
        kClockOffset + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
        h);
  }
}

}  // namespace hexapod::services
