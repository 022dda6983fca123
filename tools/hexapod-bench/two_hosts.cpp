// hexapod-bench two-hosts: the two-host site (deploy/site/example.pbtxt) in two network
// namespaces, in real time, as ctest two_hosts_site runs it (tests/integration/two_hosts_site.sh
// with build/tests/two_hosts_check): hexapodctl moves from the dome, a steady window of
// --seconds, a controller restart, a stopped discovery server, a 2 s partition. Root only.
// Its last line: the checker's figures under the keys of issue 14 (docs/deployment.md).
#include "bench.hpp"
#include "hexapod/cli/app.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

namespace hexapod::bench {
namespace {

struct TwoHostsOptions {
  double seconds = 10;
  int domain = 102;
  std::string clock = "realtime";
  bool secure = false;
};

int runTwoHosts(const TwoHostsOptions& o) {
  namespace fs = std::filesystem;
  const std::string script =
      std::string(HEXAPOD_SOURCE_DIR) + "/tests/integration/two_hosts_site.sh";
  const std::string site = std::string(HEXAPOD_SOURCE_DIR) + "/deploy/site/example.pbtxt";
  const std::string bin = fs::read_symlink("/proc/self/exe").parent_path().string();
  const std::string check = std::string(HEXAPOD_BINARY_DIR) + "/tests/two_hosts_check";
  if (geteuid() != 0) {
    fmt::print(stderr, "hexapod-bench two-hosts: needs root (ip netns, iptables)\n");
    return 1;
  }
  if (!fs::exists(check)) {
    fmt::print(stderr,
               "hexapod-bench two-hosts: {} not built (cmake --build build --target "
               "two_hosts_check)\n",
               check);
    return 1;
  }
  const std::string cmd =
      fmt::format("TWO_HOSTS_CLOCK={} TWO_HOSTS_SECURE={} bash '{}' '{}' '{}' '{}' {} {} 2>&1",
                  o.clock, o.secure ? 1 : 0, script, bin, site, check, o.domain, o.seconds);
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return 1;
  std::string last_json;
  char line[4096];
  while (std::fgets(line, sizeof line, p)) {
    std::fputs(line, stderr);
    if (line[0] == '{') last_json = line;
  }
  const int st = pclose(p);
  const int rc = WIFEXITED(st) ? WEXITSTATUS(st) : 1;
  if (last_json.empty()) {
    fmt::print(stderr, "hexapod-bench two-hosts: the check printed no figures (exit {})\n", rc);
    return rc == 77 ? 77 : 1;
  }
  const auto j = nlohmann::json::parse(last_json, nullptr, false);
  if (j.is_object() && j.contains("tracker") && j["tracker"].is_object()) {
    // The loop on the tracker in detail, and the machine's floor in the same window.
    const auto& t = j["tracker"];
    auto n = [&](const char* k) {
      return t.contains(k) && t[k].is_number() ? t[k].get<double>() : -1.0;
    };
    fmt::print(stderr,
               "two-hosts: tracker loop: {:.0f} steps, {:.0f} skipped by the simulator, in time by "
               "sample {:.4f}; late at SensorLengths {:.0f}, PlatformState {:.0f}, "
               "ActuatorCommand {:.0f}; latency p50 {:.0f} us, p99 {:.0f} us; timer floor: late "
               "{:.5f}, wake p99 {:.0f} us\n",
               n("steps"), n("skipped_steps"), n("in_time_fraction_by_seq"), n("late_at_sensor"),
               n("late_at_state"), n("late_at_command"), n("latency_us_p50"), n("latency_us_p99"),
               n("timer_late_fraction"), n("timer_wake_us_p99"));
    fmt::print(stderr, "two-hosts: tracker {}\n", t.dump());
  }
  nlohmann::ordered_json out;
  for (const char* k : {"cycles", "in_time_fraction", "pose_error_um", "setpoint_latency_us_p50",
                        "setpoint_latency_us_p99", "recorded_samples", "recorder_gaps",
                        "partition_hold", "rediscovery_ms", "discovery_failover_ok"})
    out[k] = j.is_object() && j.contains(k) ? j[k] : nlohmann::json();
  printResult(out);
  return rc;
}

}  // namespace

Run addTwoHosts(CLI::App& bench) {
  auto o = std::make_shared<TwoHostsOptions>();
  CLI::App* sub = bench.add_subcommand(
      "two-hosts",
      "The two-host site in two network namespaces (root): moves from the dome, a steady window, "
      "a controller restart, a stopped discovery server, a 2 s partition");
  cli::addQuantity(*sub, "--seconds", o->seconds, cli::Dimension::Time,
                   "Length of the steady window", {0, 1.0, 3600.0, "s"});
  cli::addDomain(*sub, o->domain, "DDS domain id")->capture_default_str();
  sub->add_option("--clock", o->clock, "realtime or lockstep")
      ->capture_default_str()
      ->check(CLI::IsMember({"realtime", "lockstep"}));
  sub->add_flag("--secure", o->secure,
                "The site made secure (DDS-Security, throw-away identities, no discovery server: "
                "docs/deployment.md)");
  return [o] { return runTwoHosts(*o); };
}

}  // namespace hexapod::bench
