// A service given a bad configuration exits non-zero with a message naming the file and
// the field (or the line); a malformed QoS profile file fails loudly.
#include "system_fixture.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>
#include <vector>

namespace hexapod {

namespace {

struct Result {
  int code = -1;
  std::string output;
};

// Runs a service binary directly with `args` until it exits; its exit code and output.
Result runBinary(const std::string& service, std::vector<std::string> args,
                 const std::string& out) {
  args.insert(args.begin(), std::string(HEXAPOD_BIN_DIR) + "/" + service);
  dds::ProcessGroup g;
  g.spawn(service, args, out);
  Result r;
  r.code = g.wait(service, std::chrono::seconds(20));
  std::ifstream f(out);
  std::stringstream ss;
  ss << f.rdbuf();
  r.output = ss.str();
  return r;
}

Result runService(const std::string& service, const std::string& config, int domain,
                  const std::string& name) {
  dds::SystemOptions o;
  o.cpu_plan = false;
  o.domain_id = domain;
  o.bin_dir = HEXAPOD_BIN_DIR;
  o.deploy_dir = HEXAPOD_DEPLOY_DIR_FOR_TESTS;
  o.log_dir = test::logDir(name);
  o.configs = {{service, config}};
  auto cmd = dds::serviceCommand(o, service);
  cmd.erase(cmd.begin());
  return runBinary(service, cmd, o.log_dir + "/" + service + ".out");
}

std::string writeFile(const std::string& dir, const std::string& name, const std::string& text) {
  std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string common(const std::string& deploy) {
  return "common { domain_id: 1 qos_profile_file: \"" + deploy + "/qos/single_host.xml\" }\n";
}

}  // namespace

TEST_CASE("bad config: out-of-range field -> exit 3 naming file, line and field", "[integration]") {
  const std::string deploy = HEXAPOD_DEPLOY_DIR_FOR_TESTS;
  const std::string dir = test::logDir("config");
  const auto path = writeFile(dir, "controller_bad.pbtxt",
                              common(deploy) + "geometry_file: \"" + deploy +
                                  "/geometry/example.pbtxt\"\n" + "pid { kp_n_per_m: -5 }\n");
  const auto r = runService("controller", path, 162, "config-range");
  INFO(r.output);
  CHECK(r.code == 3);
  CHECK_THAT(r.output, Catch::Contains(path));
  CHECK_THAT(r.output, Catch::Contains("pid.kp_n_per_m"));
}

TEST_CASE("bad config: unknown field and missing domain id", "[integration]") {
  const std::string deploy = HEXAPOD_DEPLOY_DIR_FOR_TESTS;
  const std::string dir = test::logDir("config2");
  const auto unknown = writeFile(dir, "encoder_unknown.pbtxt",
                                 common(deploy) + "max_rate_m_per_s: 0.05\nmax_speed: 3\n");
  auto r = runService("encoder_io", unknown, 162, "config-unknown");
  INFO(r.output);
  CHECK(r.code == 3);
  CHECK_THAT(r.output, Catch::Contains(unknown + ":3"));
  CHECK_THAT(r.output, Catch::Contains("max_speed"));

  // No domain id in the file and none on the command line: the launcher always passes one,
  // so call the binary directly.
  const auto nodomain = writeFile(dir, "actuator_nodomain.pbtxt",
                                  "common { qos_profile_file: \"" + deploy +
                                      "/qos/single_host.xml\" }\n"
                                      "force_limit_n: 30000\ncommand_timeout_ms: 5\n");
  const auto n = runBinary("actuator_io", {"--config", nodomain}, dir + "/nodomain.out");
  INFO(n.output);
  CHECK(n.code == 3);
  CHECK_THAT(n.output, Catch::Contains("common.domain_id"));
}

TEST_CASE("malformed QoS profile file -> exit 4, no silent fallback to defaults", "[integration]") {
  const std::string deploy = HEXAPOD_DEPLOY_DIR_FOR_TESTS;
  const std::string dir = test::logDir("qos");
  const auto xml = writeFile(dir, "broken.xml",
                             "<profiles><participant profile_name=\"hexapod.participant\">\n");
  const auto cfg = writeFile(dir, "actuator.pbtxt",
                             "common { domain_id: 1 qos_profile_file: \"" + xml +
                                 "\" }\nforce_limit_n: 30000\ncommand_timeout_ms: 5\n");
  const auto r = runBinary("actuator_io", {"--config", cfg}, dir + "/qos.out");
  INFO(r.output);
  CHECK(r.code == 4);
  CHECK_THAT(r.output, Catch::Contains(xml));
}

TEST_CASE("CPU plan: idle_poll without cpus -> exit 3 naming the field, a bad --cpus -> exit 2",
          "[integration]") {
  const std::string deploy = HEXAPOD_DEPLOY_DIR_FOR_TESTS;
  const std::string dir = test::logDir("cpuplan");
  const auto cfg = writeFile(dir, "actuator_poll.pbtxt",
                             "common { domain_id: 1 qos_profile_file: \"" + deploy +
                                 "/qos/single_host.xml\" idle_poll: true }\nforce_limit_n: "
                                 "30000\ncommand_timeout_ms: 5\n");
  auto r = runService("actuator_io", cfg, 163, "cpuplan-poll");
  INFO(r.output);
  CHECK(r.code == 3);
  CHECK_THAT(r.output, Catch::Contains("common.idle_poll"));

  const auto bad = runBinary("actuator_io",
                             {"--config", deploy + "/services/actuator_io.pbtxt", "--cpus", "1,x"},
                             dir + "/cpus.out");
  INFO(bad.output);
  CHECK(bad.code == 2);
  CHECK_THAT(bad.output, Catch::Contains("\"x\" is not a CPU number"));
}

TEST_CASE("recorder: a bad --domain or --seconds is a usage error naming the option (exit 2)",
          "[integration]") {
  const std::string deploy = HEXAPOD_DEPLOY_DIR_FOR_TESTS;
  const std::string dir = test::logDir("recorder-args");
  const std::string cfg = deploy + "/services/recorder.pbtxt";
  for (const std::string bad : {"5x", "-1", "", "233"}) {
    const auto r =
        runBinary("recorder", {"--config", cfg, "--domain", bad, "--output", dir + "/rec"},
                  dir + "/domain.out");
    INFO(r.output);
    CHECK(r.code == 2);
    CHECK_THAT(r.output, Catch::Contains("recorder: --domain: '" + bad +
                                         "' is not a DDS domain id (an integer 0 to 232)"));
    CHECK_THAT(r.output, Catch::Contains("Run 'recorder --help' for the options."));
  }
  // The unit grammar: a time needs its unit, and a length is not one.
  for (const std::string bad : {"2x", "2", "1m"}) {
    const auto s =
        runBinary("recorder", {"--config", cfg, "--seconds", bad, "--output", dir + "/rec"},
                  dir + "/seconds.out");
    INFO(s.output);
    CHECK(s.code == 2);
    CHECK_THAT(s.output, Catch::Contains("recorder: --seconds: '" + bad + "'") &&
                             Catch::Contains("expected a time with a unit (s, ms, us, min, h)"));
  }
  const auto z =
      runBinary("recorder", {"--config", cfg, "--seconds", "0s", "--output", dir + "/rec"},
                dir + "/zero.out");
  INFO(z.output);
  CHECK(z.code == 2);
  CHECK_THAT(z.output, Catch::Contains("recorder: --seconds 0: must be a number of seconds > 0"));
  const auto m = runBinary("recorder", {"--config", cfg, "--domain"}, dir + "/missing.out");
  INFO(m.output);
  CHECK(m.code == 2);
  CHECK_THAT(m.output, Catch::Contains("recorder: --domain: 1 required N missing"));
  CHECK_FALSE(std::filesystem::exists(dir + "/rec"));  // nothing recorded on a usage error
}

TEST_CASE("recorder: a broken config -> exit 3 naming file, line and field", "[integration]") {
  const std::string fixture = std::string(HEXAPOD_DEPLOY_DIR_FOR_TESTS) +
                              "/../tests/unit/services/fixtures/recorder_bad_nice.pbtxt";
  const auto r =
      runBinary("recorder", {"--config", fixture}, test::logDir("recorder-config") + "/nice.out");
  INFO(r.output);
  CHECK(r.code == 3);
  CHECK_THAT(r.output, Catch::Contains("recorder: configuration error: " + fixture + ":5:"));
  CHECK_THAT(r.output, Catch::Contains(": nice: must be within -20..19"));
}

namespace {
std::string procField(const std::string& status_file, const std::string& key) {
  std::ifstream f(status_file);
  std::string line;
  while (std::getline(f, line))
    if (line.rfind(key + ":", 0) == 0) {
      const auto v = line.find_first_not_of(" \t", key.size() + 1);
      return v == std::string::npos ? "" : line.substr(v);
    }
  return "";
}
}  // namespace

TEST_CASE(
    "CPU plan: a controller with cpus 1 and idle_poll runs on CPU 1 with one SCHED_IDLE poller "
    "there",
    "[integration]") {
  if (sysconf(_SC_NPROCESSORS_ONLN) < 2) {
    WARN("needs 2 CPUs: the plan under test puts the controller on CPU 1");
    return;
  }
  const std::string deploy = HEXAPOD_DEPLOY_DIR_FOR_TESTS;
  const std::string dir = test::logDir("cpuplan-run");
  // The deployed controller config with the plan switched on (its relative paths made absolute).
  std::ifstream in(deploy + "/services/controller.pbtxt");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto replaceAll = [&](const std::string& from, const std::string& to) {
    for (std::size_t at = text.find(from); at != std::string::npos;
         at = text.find(from, at + to.size()))
      text.replace(at, from.size(), to);
  };
  replaceAll("\"../", "\"" + deploy + "/");
  replaceAll("common {", "common {\n  cpus: 1\n  idle_poll: true");
  const auto cfg = writeFile(dir, "controller_plan.pbtxt", text);
  dds::ProcessGroup g;
  const pid_t pid = g.spawn("controller",
                            {std::string(HEXAPOD_BIN_DIR) + "/controller", "--config", cfg,
                             "--domain", "164", "--clock", "realtime", "--log-dir", dir},
                            dir + "/controller.out");
  // The poller starts with the participant; give the process time to get there.
  int pollers = 0, on_cpu1 = 0, threads = 0;
  for (int attempt = 0; attempt < 100 && pollers == 0; ++attempt) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    pollers = on_cpu1 = threads = 0;
    const std::string task_dir = "/proc/" + std::to_string(pid) + "/task";
    if (!std::filesystem::exists(task_dir)) break;
    for (const auto& t : std::filesystem::directory_iterator(task_dir)) {
      ++threads;
      const std::string cpus = procField(t.path().string() + "/status", "Cpus_allowed_list");
      if (cpus == "1") ++on_cpu1;
      std::ifstream stat(t.path().string() + "/stat");
      std::string all((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
      // policy is field 41, after the ")" that closes the command name
      std::istringstream rest(all.substr(all.rfind(')') + 2));
      std::string field;
      int policy = -1;
      for (int i = 3; i <= 41 && rest >> field; ++i)
        if (i == 41) policy = std::stoi(field);
      if (policy == 5 && cpus == "1") ++pollers;  // SCHED_IDLE
    }
  }
  g.signal("controller", SIGTERM);
  const int code = g.wait("controller", std::chrono::seconds(10));
  std::ifstream f(dir + "/controller.out");
  std::stringstream ss;
  ss << f.rdbuf();
  INFO(ss.str());
  CHECK(pollers == 1);
  CHECK(on_cpu1 >= threads - 2);  // all but threads created before the participant (logging)
  CHECK(code == 0);
}

}  // namespace hexapod
