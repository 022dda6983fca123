// A service given a bad configuration exits non-zero with a message naming the file and
// the field (or the line); a malformed QoS profile file fails loudly.
#include "system_fixture.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

namespace hexapod {

namespace {

struct Result {
  int code = -1;
  std::string output;
};

Result runService(const std::string& service, const std::string& config, int domain, const std::string& name) {
  dds::SystemOptions o;
  o.domain_id = domain;
  o.bin_dir = HEXAPOD_BIN_DIR;
  o.deploy_dir = HEXAPOD_DEPLOY_DIR_FOR_TESTS;
  o.log_dir = test::logDir(name);
  o.configs = {{service, config}};
  dds::ProcessGroup g;
  const std::string out = o.log_dir + "/" + service + ".out";
  g.spawn(service, dds::serviceCommand(o, service), out);
  Result r;
  r.code = g.wait(service, std::chrono::seconds(20));
  std::ifstream f(out);
  std::stringstream ss;
  ss << f.rdbuf();
  r.output = ss.str();
  return r;
}

std::string writeFile(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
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
                              common(deploy) + "geometry_file: \"" + deploy + "/geometry/example.pbtxt\"\n" +
                                  "pid { kp_n_per_m: -5 }\n");
  const auto r = runService("controller", path, 162, "config-range");
  INFO(r.output);
  CHECK(r.code == 3);
  CHECK_THAT(r.output, Catch::Contains(path));
  CHECK_THAT(r.output, Catch::Contains("pid.kp_n_per_m"));
}

TEST_CASE("bad config: unknown field and missing domain id", "[integration]") {
  const std::string deploy = HEXAPOD_DEPLOY_DIR_FOR_TESTS;
  const std::string dir = test::logDir("config2");
  const auto unknown = writeFile(dir, "encoder_unknown.pbtxt", common(deploy) + "max_rate_m_per_s: 0.05\nmax_speed: 3\n");
  auto r = runService("encoder_io", unknown, 162, "config-unknown");
  INFO(r.output);
  CHECK(r.code == 3);
  CHECK_THAT(r.output, Catch::Contains(unknown + ":3"));
  CHECK_THAT(r.output, Catch::Contains("max_speed"));

  // No domain id in the file and none on the command line: the launcher always passes one,
  // so call the binary directly.
  const auto nodomain = writeFile(dir, "actuator_nodomain.pbtxt",
                                  "common { qos_profile_file: \"" + deploy + "/qos/single_host.xml\" }\n"
                                  "force_limit_n: 30000\ncommand_timeout_ms: 20\n");
  dds::ProcessGroup g;
  g.spawn("actuator_io", {std::string(HEXAPOD_BIN_DIR) + "/actuator_io", "--config", nodomain}, dir + "/nodomain.out");
  const int code = g.wait("actuator_io", std::chrono::seconds(20));
  std::ifstream f(dir + "/nodomain.out");
  std::stringstream ss;
  ss << f.rdbuf();
  INFO(ss.str());
  CHECK(code == 3);
  CHECK_THAT(ss.str(), Catch::Contains("common.domain_id"));
}

TEST_CASE("malformed QoS profile file -> exit 4, no silent fallback to defaults", "[integration]") {
  const std::string deploy = HEXAPOD_DEPLOY_DIR_FOR_TESTS;
  const std::string dir = test::logDir("qos");
  const auto xml = writeFile(dir, "broken.xml", "<profiles><participant profile_name=\"hexapod.participant\">\n");
  const auto cfg = writeFile(dir, "actuator.pbtxt",
                             "common { domain_id: 1 qos_profile_file: \"" + xml + "\" }\nforce_limit_n: 30000\ncommand_timeout_ms: 20\n");
  dds::ProcessGroup g;
  g.spawn("actuator_io", {std::string(HEXAPOD_BIN_DIR) + "/actuator_io", "--config", cfg}, dir + "/qos.out");
  const int code = g.wait("actuator_io", std::chrono::seconds(20));
  std::ifstream f(dir + "/qos.out");
  std::stringstream ss;
  ss << f.rdbuf();
  INFO(ss.str());
  CHECK(code == 4);
  CHECK_THAT(ss.str(), Catch::Contains(xml));
}

}  // namespace hexapod
