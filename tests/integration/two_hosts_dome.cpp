// The "dome" side of the two-host test (two_hosts.sh runs it in the dome network namespace,
// next to trajectory_planner; the loop runs in the tracker namespace). A participant of its own
// with deploy/qos/two_hosts.xml (UDP only, discovery through the server on the tracker host,
// no multicast) checks that the loop closes across the link:
//   - before its participant exists, a non-loopback interface is RUNNING (else Fast DDS would
//     announce 127.0.0.1 only and nobody on the other host could answer; see two_hosts.sh),
//   - Health of all six services (both hosts) is received here: discovery works,
//   - PlatformState (tracker) is received here and valid,
//   - ENABLE and a move sent here go to the planner, whose Setpoints reach the controller on
//     the tracker host: it commands FORCE, and the simulated platform (SimTruth, tracker)
//     settles on the setpoint.
// Usage: two_hosts_dome --domain N --profile FILE. Exit 0 when every check holds, 1 otherwise;
// the last line is one JSON object with the figures.
#include "system_fixture.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

namespace hexapod {
namespace {
int failures = 0;
void check(bool ok, const std::string& what) {
  fmt::print(stderr, "{}: {}\n", ok ? "ok  " : "FAIL", what.c_str());
  if (!ok) ++failures;
}

// The IPv4 interfaces as Fast DDS 2.9 sees them when it creates a participant: it announces the
// addresses of the interfaces flagged RUNNING (IPFinder::getIPs skips the others) and, if none but
// loopback is, 127.0.0.1 only -- which nobody on the other host can reach. Checked and printed.
std::string ipv4Interfaces(bool& non_loopback_running) {
  non_loopback_running = false;
  std::string out;
  ifaddrs* ifa = nullptr;
  if (getifaddrs(&ifa) != 0) return "(getifaddrs failed)";
  for (const ifaddrs* i = ifa; i; i = i->ifa_next) {
    if (!i->ifa_addr || i->ifa_addr->sa_family != AF_INET) continue;
    char a[INET_ADDRSTRLEN] = {};
    inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(i->ifa_addr)->sin_addr, a, sizeof a);
    if ((i->ifa_flags & IFF_RUNNING) && !(i->ifa_flags & IFF_LOOPBACK)) non_loopback_running = true;
    out += std::string(out.empty() ? "" : ", ") + i->ifa_name + " " + a +
           ((i->ifa_flags & IFF_UP) ? " UP" : " down") +
           ((i->ifa_flags & IFF_RUNNING) ? " RUNNING" : " not-RUNNING");
  }
  freeifaddrs(ifa);
  return out;
}
}  // namespace

int run(int argc, char** argv) {
  int domain = -1;
  std::string profile;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--domain")
      domain = std::stoi(argv[i + 1]);
    else if (a == "--profile")
      profile = argv[i + 1];
  }
  if (domain < 0 || profile.empty()) {
    fmt::print(stderr, "usage: two_hosts_dome --domain N --profile FILE\n");
    return 2;
  }
  try {
    test::System sys(domain, dds::ClockMode::RealTime, "two-hosts-dome");  // starts nothing here
    bool reachable = false;
    const std::string ifs = ipv4Interfaces(reachable);
    check(reachable,
          "an IPv4 interface other than loopback is RUNNING before the participant is created (" +
              ifs + ")");
    if (!reachable) return 1;
    // SCHED_FIFO 20 like the bench's observer: the checking receiver must not be the bottleneck.
    sys.node = std::make_unique<dds::Node>(
        dds::NodeOptions{domain, profile, "hexapod.participant", "two-hosts-dome", 20});
    sys.monitor = std::make_unique<dds::Monitor>(*sys.node);
    const bool ready = sys.monitor->waitReady({"hexapod_sim", "encoder_io", "state_estimator",
                                               "controller", "actuator_io", "trajectory_planner"},
                                              std::chrono::seconds(90));
    check(ready, "Health of all six services (tracker and dome) received on the dome host");
    if (!ready) {
      // Say what did arrive: which services' Health, and which loop topics (waitReady needs all).
      std::string got;
      for (const auto& [name, h] : sys.monitor->health()) got += " " + name;
      fmt::print(stderr, "  Health received from:{}\n", got.empty() ? " (none)" : got.c_str());
      fmt::print(stderr, "  PlatformState {}, Setpoint {}, ActuatorCommand {}\n",
                 sys.monitor->state() ? "yes" : "no", sys.monitor->setpoint() ? "yes" : "no",
                 sys.monitor->command() ? "yes" : "no");
      return 1;
    }
    const bool state = dds::Monitor::waitUntil(
        [&] {
          auto s = sys.monitor->state();
          return s && s->valid();
        },
        std::chrono::seconds(20));
    check(state, "a valid PlatformState from the tracker host received on the dome host");
    if (!state) return 1;
    test::System::settle();

    // Enable through the planner (dome); the controller (tracker) follows Setpoint.enable, then
    // one move. A scheduler stall of this loaded 2-core VM can trip the controller's or the
    // planner's safe state (both are right to): clear, enable and move again, up to 3 times,
    // as the single-host safe-state test does. Every attempt must close the loop across the
    // link; only the stall is forgiven.
    std::optional<msg::ActuatorCommand> cmd;
    std::optional<msg::Setpoint> sp0;
    auto move = msg::ACK_IN_PROGRESS;
    bool enabled = false;
    int attempts = 0;
    const std::array<double, 3> target = {0.002, -0.001, 0.001};
    for (; attempts < 3; ++attempts) {
      sys.command(msg::CMD_CLEAR_FAULT, {0, 0, 0}, {0, 0, 0}, std::chrono::seconds(5));
      sys.command(msg::CMD_DISABLE, {0, 0, 0}, {0, 0, 0}, std::chrono::seconds(5));
      if (sys.command(msg::CMD_ENABLE, {0, 0, 0}, {0, 0, 0}, std::chrono::seconds(5)) !=
          msg::ACK_COMPLETED)
        continue;
      dds::Monitor::waitUntil(
          [&] {
            auto c = sys.monitor->command();
            return c && c->mode() == msg::ACTUATOR_FORCE;
          },
          std::chrono::seconds(2));
      cmd = sys.monitor->command();
      if (!cmd || cmd->mode() != msg::ACTUATOR_FORCE) {
        fmt::print(stderr, "note: controller not in FORCE after enable (fault {}), again\n",
                   cmd ? cmd->fault_code() : 0u);
        continue;
      }
      enabled = true;
      sp0 = sys.monitor->setpoint();
      // Alternate the sign so a retry moves by >= 2.4 mm wherever the last attempt stopped.
      const double sg = attempts % 2 == 0 ? 1.0 : -1.0;
      move = sys.command(msg::CMD_MOVE_ABSOLUTE, {sg * target[0], sg * target[1], sg * target[2]},
                         {0, 0, sg * 0.0005}, std::chrono::seconds(30));
      // Settle (the law: ~0.5 s) for 1.5 s of simulated time, counted in simulator steps (1 kHz):
      // in lockstep a busy machine runs them slower than the wall clock.
      if (const auto t0 = sys.monitor->truth()) {
        const auto seq0 = t0->header().source_seq();
        dds::Monitor::waitUntil(
            [&] {
              auto t = sys.monitor->truth();
              return t && t->header().source_seq() > seq0 + 1500;
            },
            std::chrono::seconds(60));
      }
      cmd = sys.monitor->command();
      if (move == msg::ACK_COMPLETED && cmd && cmd->mode() == msg::ACTUATOR_FORCE) break;
      fmt::print(stderr, "note: move ack {}, controller fault {} (a stall?), again\n",
                 static_cast<int>(move), cmd ? cmd->fault_code() : 0u);
    }
    check(enabled, "setpoints from the dome host enabled the controller on the tracker host");
    check(move == msg::ACK_COMPLETED, "move planned on the dome host completed");
    const auto truth = sys.monitor->truth();
    const auto sp = sys.monitor->setpoint();
    double err_um = -1, err_urad = -1, moved_mm = -1;
    if (truth && sp) {
      const Vector6d e = difference(test::toPose(truth->pose()), test::toPose(sp->pose()));
      err_um = 1e6 * e.head<3>().norm();
      err_urad = 1e6 * e.tail<3>().norm();
      if (sp0)
        moved_mm =
            1e3 * difference(test::toPose(sp->pose()), test::toPose(sp0->pose())).head<3>().norm();
    }
    check(truth && sp, "SimTruth (tracker) and Setpoint (dome) received");
    check(moved_mm > 1.0,
          "the setpoint moved (by " + std::to_string(moved_mm) + " mm; target 2.4 mm)");
    check(err_um >= 0 && err_um < 1.0 && err_urad < 1.0,
          "the platform settled on the setpoint across the two hosts (< 1 um, < 1 urad)");
    check(cmd && cmd->mode() == msg::ACTUATOR_FORCE, "the controller still commands FORCE");
    fmt::print(stderr, "attempts: {}\n", attempts + 1);
    const auto stats = sys.monitor->loopStats();
    // Rounded to the digits the line always had: it is read by people, further digits are noise.
    auto rounded = [](double v, int digits) {
      const double scale = std::pow(10.0, digits);
      return std::round(v * scale) / scale;
    };
    nlohmann::ordered_json line;
    line["pose_error_um"] = rounded(err_um, 4);
    line["pose_error_urad"] = rounded(err_urad, 4);
    line["setpoint_moved_mm"] = rounded(moved_mm, 3);
    line["cycles"] = stats.cycles;
    line["loop_rate_hz"] = rounded(stats.loop_rate_hz, 1);
    line["latency_to_dome_us_p50"] = rounded(stats.latency.p50_us, 1);
    line["latency_to_dome_us_p99"] = rounded(stats.latency.p99_us, 1);
    line["failures"] = failures;
    fmt::print("{}\n", line.dump());
    // Leave the loop braked before the services are stopped.
    sys.command(msg::CMD_DISABLE, {0, 0, 0}, {0, 0, 0}, std::chrono::seconds(5));
  } catch (const std::exception& e) {
    fmt::print(stderr, "FAIL: {}\n", e.what());
    return 1;
  }
  return failures == 0 ? 0 : 1;
}

}  // namespace hexapod

int main(int argc, char** argv) { return hexapod::run(argc, argv); }
