// hexapod-run's text: the live line names states in words, a pipe gets plain timestamped
// lines at most once a second, the summary says what ran.
#include "live_status.hpp"

#include <catch2/catch.hpp>

#include <algorithm>

using namespace hexapod::run;
using Catch::Matchers::Contains;

namespace {
std::vector<ServiceView> six(ServiceState s) {
  std::vector<ServiceView> v;
  for (const char* n : {"sim", "encoder", "estimator", "controller", "actuator", "planner"})
    v.push_back({n, s});
  return v;
}
}  // namespace

TEST_CASE("run: states in words", "[run][live]") {
  CHECK(std::string(toWords(HexapodState::Moving)) == "MOVING");
  CHECK(std::string(toWords(HexapodState::Idle)) == "IDLE");
  CHECK(std::string(toWords(HexapodState::Tracking)) == "TRACKING");
  CHECK(std::string(toWords(HexapodState::Stopping)) == "STOPPING");
  CHECK(std::string(toWords(HexapodState::Disabled)) == "DISABLED");
  CHECK(std::string(toWords(HexapodState::Fault)) == "FAULT");
  CHECK(std::string(toWords(HexapodState::Unknown)) == "no status");
  CHECK(std::string(toWords(ServiceState::Enabled)) == "enabled");
  CHECK(std::string(toWords(ServiceState::Unknown)) == "no heartbeat");
}

TEST_CASE("run: services agree or the exceptions are named", "[run][live]") {
  CHECK(servicesInWords(six(ServiceState::Enabled)) == "all 6 enabled");
  auto v = six(ServiceState::Enabled);
  v[3].state = ServiceState::Fault;
  v[5].state = ServiceState::Standby;
  CHECK(servicesInWords(v) == "4 enabled, controller FAULT, planner standby");
  v = six(ServiceState::Unknown);
  v[0].state = ServiceState::Starting;
  CHECK(servicesInWords(v) == "5 no heartbeat, sim starting");
  CHECK(servicesInWords({}) == "none");
}

TEST_CASE("run: the live line says what moves, not a letter code", "[run][live]") {
  LiveStatus s;
  s.elapsed_s = 12.34;
  s.step = "move +x 20mm";
  s.hexapod = HexapodState::Moving;
  s.services = six(ServiceState::Enabled);
  s.error_um = 1.2345;
  s.error_urad = 0.5;
  s.loop_rate_hz = 999.6;
  s.latency_p50_us = 120;
  s.latency_p99_us = 300;
  s.actuators_in_force = true;
  const std::string line = formatLive(s);
  CHECK(line ==
        "  12.3s move +x 20mm | hexapod MOVING | services all 6 enabled | err 1.234 um 0.500 urad "
        "| 1000 Hz | latency p50 120 us p99 300 us | actuators force");
  CHECK(line.find('\r') == std::string::npos);
  CHECK(line.find('\n') == std::string::npos);
  s.error_um.reset();
  s.actuators_in_force = false;
  CHECK_THAT(formatLive(s), Contains("err n/a") && Contains("actuators braked"));
}

TEST_CASE("run: a terminal gets one rewritten line", "[run][live]") {
  LiveWriter w(true);
  CHECK(w.finish().empty());  // nothing open yet
  CHECK(w.update(0.0, "T", "long line") == "\rlong line");
  CHECK(w.update(0.1, "T", "short") == "\rshort    ");  // pads over the longer line
  CHECK(w.update(0.2, "T", "short") == "\rshort");
  CHECK(w.finish() == "\n");
  CHECK(w.finish().empty());
}

TEST_CASE("run: a pipe gets timestamped plain lines, at most one per second", "[run][live]") {
  LiveWriter w(false);
  CHECK(w.update(10.0, "2026-12-19T18:40:01Z", "a") == "2026-12-19T18:40:01Z a\n");
  CHECK(w.update(10.5, "2026-12-19T18:40:01Z", "b").empty());
  CHECK(w.update(10.99, "2026-12-19T18:40:01Z", "c").empty());
  CHECK(w.update(11.0, "2026-12-19T18:40:02Z", "d") == "2026-12-19T18:40:02Z d\n");
  CHECK(w.finish().empty());
  std::string all;
  for (int i = 0; i < 50; ++i) all += w.update(20.0 + 0.2 * i, "S", "x");
  CHECK(std::count(all.begin(), all.end(), '\n') == 10);
  CHECK(all.find('\r') == std::string::npos);
}

TEST_CASE("run: the summary says what ran", "[run][summary]") {
  Outcome o;
  o.mode = RunMode::Demo;
  o.ok = true;
  CHECK(outcomeLine(o) == "  demo:                completed");
  o.ok = false;
  o.failed_step = "move rz";
  CHECK(outcomeLine(o) == "  demo:                FAILED at move rz");
  o.interrupted = true;
  CHECK(outcomeLine(o) == "  demo:                interrupted");

  Outcome h;
  h.mode = RunMode::Hold;
  h.ok = true;
  h.held_s = 10.04;
  CHECK(outcomeLine(h) == "  hold:                held 10.0 s; no demo (--hold)");
  CHECK_THAT(outcomeLine(h), !Contains("completed"));
  h.interrupted = true;
  CHECK(outcomeLine(h) == "  hold:                interrupted after 10.0 s; no demo (--hold)");
  h.ok = false;
  h.failed_step = "enable";
  CHECK(outcomeLine(h) == "  hold:                FAILED at enable; no demo (--hold)");

  Outcome n;
  n.mode = RunMode::NoDemo;
  n.ok = true;
  CHECK_THAT(outcomeLine(n), Contains("start:") && Contains("--no-demo") && !Contains("demo: "));
}
