// hexapod-console's config: the deployed file loads; a wrong field is named with its line.
#include "console_config.hpp"
#include "hexapod/config/text_proto.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace hexapod;
using namespace hexapod::console;
using Catch::Matchers::Contains;

namespace {

const std::string kDeploy = HEXAPOD_DEPLOY_DIR_FOR_TESTS;

/// The deployed config with its "../" paths made absolute and `from` replaced by `to`.
std::string variant(const std::string& from, const std::string& to) {
  std::ifstream in(kDeploy + "/services/console.pbtxt");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  for (std::size_t p; (p = s.find("\"../")) != std::string::npos;)
    s.replace(p, 4, "\"" + kDeploy + "/");
  if (!from.empty()) {
    const auto at = s.find(from);
    REQUIRE(at != std::string::npos);
    s.replace(at, from.size(), to);
  }
  const auto path = std::filesystem::temp_directory_path() /
                    ("console-test-" + std::to_string(getpid()) + ".pbtxt");
  std::ofstream(path) << s;
  return path.string();
}

ConsoleSettings load(const std::string& file, std::map<std::string, std::string> options = {}) {
  hexapod::dds::ServiceArgs a;
  a.config_file = file;
  a.options = std::move(options);
  hexapod::dds::ServiceContext ctx;
  return loadConsoleConfig(a, ctx);
}

std::string configError(const std::string& file) {
  try {
    load(file);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "loaded";
}

}  // namespace

TEST_CASE("the deployed console config loads", "[console][config]") {
  const auto s = load(kDeploy + "/services/console.pbtxt");
  CHECK(s.bind_address == "127.0.0.1");
  CHECK(s.port == 8080);
  CHECK(s.stream_rate_hz == 30);
  CHECK(std::filesystem::exists(s.www_dir + "/index.html"));
  CHECK(s.geometry.name.size() > 0);
}

TEST_CASE("console config errors name the field", "[console][config][fault]") {
  CHECK_THAT(configError(variant("stream_rate_hz: 30", "stream_rate_hz: 0.5")),
             Contains("stream_rate_hz"));
  CHECK_THAT(configError(variant("stream_rate_hz: 30", "stream_rate_hz: 0.5")),
             Contains("console-test-"));
  CHECK_THAT(configError(variant("bind_address: \"127.0.0.1\"", "bind_address: \"localhost:80\"")),
             Contains("bind_address"));
  CHECK_THAT(configError(variant("port: 8080", "port: 70000")), Contains("port"));
  CHECK_THAT(configError(variant("command_valid_for_s: 5", "command_valid_for_s: -1")),
             Contains("command_valid_for_s"));
  CHECK_THAT(configError(variant("javascript_dir: \"/usr/share/javascript\"",
                                 "javascript_dir: \"/nonexistent/js\"")),
             Contains("javascript_dir"));
  CHECK_THAT(configError(variant("stream_rate_hz: 30", "stream_rate: 30")),
             Contains("stream_rate"));  // unknown field
}

TEST_CASE("console command-line overrides are checked", "[console][config]") {
  const std::string f = variant("", "");
  CHECK(load(f, {{"--port", "0"}}).port == 0);
  CHECK(load(f, {{"--bind", "0.0.0.0"}}).bind_address == "0.0.0.0");
  CHECK_THROWS_AS(load(f, {{"--port", "80x"}}), hexapod::dds::UsageError);
  CHECK_THROWS_AS(load(f, {{"--port", "65536"}}), hexapod::dds::UsageError);
  CHECK_THROWS_AS(load(f, {{"--bind", "example.org"}}), hexapod::dds::UsageError);
  CHECK_THROWS_AS(load(f, {{"--www", "/nonexistent"}}), hexapod::dds::UsageError);
}
