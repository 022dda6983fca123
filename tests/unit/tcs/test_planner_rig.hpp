#pragma once
// A planner on the example geometry, stepped at 1 kHz against an ideal platform whose
// estimated pose is the previous setpoint (so "in position" follows from the motion itself).
#include "hexapod/config/geometry_config.hpp"
#include "hexapod/tcs/planner.hpp"

#include <catch2/catch.hpp>
#include <functional>
#include <ranges>
#include <string>
#include <vector>

namespace hexapod::test {

using namespace hexapod::trajectory;
using namespace hexapod::tcs;

using S = PlannerState;
using A = AckResult;

constexpr double kDt = 1e-3;
constexpr double kDeg = M_PI / 180;

inline PlannerConfig rigConfig() {
  PlannerConfig c;
  c.geometry = loadGeometry(HEXAPOD_SOURCE_DIR "/deploy/geometry/example.pbtxt");
  c.hard_limits.motion.translation = {0.02, 0.05, 0.5};
  c.hard_limits.motion.rotation = {5e-3, 1.25e-2, 0.125};
  c.hard_limits.workspace.translation_half_range = c.geometry.workspace.translation_half_range;
  c.hard_limits.workspace.max_rotation = c.geometry.workspace.max_rotation;
  c.initial_limits.motion.translation = {0.01, 0.02, 0.1};
  c.initial_limits.motion.rotation = {5e-3, 1e-2, 0.05};
  c.initial_limits.workspace.translation_half_range = Eigen::Vector3d::Constant(0.1);
  c.initial_limits.workspace.max_rotation = 2 * kDeg;
  c.max_sensor_condition = 10;
  return c;
}

inline UserPose user(double x_mm, double y_mm, double z_mm, double rx_deg = 0, double ry_deg = 0,
                     double rz_deg = 0) {
  UserPose u;
  u.translation = 1e-3 * Eigen::Vector3d(x_mm, y_mm, z_mm);
  u.rotation = kDeg * Eigen::Vector3d(rx_deg, ry_deg, rz_deg);
  return u;
}

struct Rig {
  explicit Rig(const PlannerConfig& c = rigConfig()) : cfg(c), planner(c) {
    estimate = c.geometry.home;
  }

  PlannerConfig cfg;
  Planner planner;
  double t = 0;
  std::optional<Pose> estimate;
  bool estimate_valid = true;
  std::optional<double> estimate_age;  // s since the PlatformState arrived (nullopt: lockstep)
  bool controller_fault = false;
  std::optional<double> controller_report_time;  // nullopt: current
  std::optional<TelescopeInput> telescope;       // the TelescopeState of each step
  std::uint64_t next_id = 1;
  std::vector<Ack> acks;
  std::vector<Event> events;
  std::vector<SetpointOut> setpoints;  // every step's output, in order
  bool record = true;

  Command cmd(CommandKind k) {
    Command c;
    c.id = next_id++;
    c.sender = "test";
    c.kind = k;
    return c;
  }
  Command move(const UserPose& u, CommandKind k = CommandKind::MoveAbsolute) {
    Command c = cmd(k);
    c.target = u;
    return c;
  }
  /// Sends and returns the acks it produced at once.
  std::vector<Ack> send(const Command& c) {
    planner.command(c, t);
    auto a = planner.takeAcks();
    acks.insert(acks.end(), a.begin(), a.end());
    auto e = planner.takeEvents();
    events.insert(events.end(), e.begin(), e.end());
    return a;
  }
  AckResult sendResult(const Command& c) {
    const auto a = send(c);
    REQUIRE(!a.empty());
    return a.back().result;
  }
  void step() {
    PlannerInputs in;
    in.time = t;
    if (estimate_valid) in.estimate = estimate;
    in.estimate_age = estimate_age;
    in.controller_fault = controller_fault;
    in.controller_text = controller_fault ? "following error" : "";
    in.controller_report_time = controller_report_time;
    in.telescope = telescope;
    const SetpointOut out = planner.step(in);
    if (record) setpoints.push_back(out);
    estimate = out.sample.pose;  // ideal platform: where it was told to be
    t += kDt;
    auto a = planner.takeAcks();
    acks.insert(acks.end(), a.begin(), a.end());
    auto e = planner.takeEvents();
    events.insert(events.end(), e.begin(), e.end());
  }
  void run(double seconds) {
    for (double end = t + seconds; t < end - 1e-12;) step();
  }
  /// Steps until pred() or `seconds` have passed; returns pred().
  bool runUntil(const std::function<bool()>& pred, double seconds) {
    for (double end = t + seconds; t < end && !pred();) step();
    return pred();
  }
  /// The latest ack of a command (Rejected if none).
  std::optional<Ack> last(std::uint64_t id) const {
    for (const Ack& a : std::views::reverse(acks))
      if (a.command_id == id) return a;
    return std::nullopt;
  }
  bool finalAck(std::uint64_t id) const {
    const auto a = last(id);
    return a && a->result != AckResult::Accepted && a->result != AckResult::InProgress;
  }
  void enable() {
    step();
    REQUIRE(sendResult(cmd(CommandKind::Enable)) == AckResult::Completed);
    step();
  }
  /// A move that must complete; returns its id.
  std::uint64_t moveTo(const UserPose& u, double timeout = 30) {
    const Command c = move(u);
    REQUIRE(sendResult(c) == AckResult::Accepted);
    REQUIRE(runUntil([&] { return finalAck(c.id); }, timeout));
    REQUIRE(last(c.id)->result == AckResult::Completed);
    return c.id;
  }
};

inline bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace hexapod::test
