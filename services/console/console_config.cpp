#include "console_config.hpp"

#include "console.pb.h"
#include "hexapod/config/geometry_config.hpp"
#include "hexapod/config/text_proto.hpp"
#include "hexapod/dds/launcher.hpp"

#include <arpa/inet.h>

#include <cmath>
#include <filesystem>

namespace hexapod::console {

namespace {
namespace fs = std::filesystem;

bool hasPage(const std::string& dir) {
  std::error_code ec;
  return !dir.empty() && fs::is_regular_file(fs::path(dir) / "index.html", ec);
}

bool isAddress(const std::string& a) {
  in_addr v4{};
  in6_addr v6{};
  return inet_pton(AF_INET, a.c_str(), &v4) == 1 || inet_pton(AF_INET6, a.c_str(), &v6) == 1;
}
}  // namespace

const std::vector<dds::ServiceOption>& consoleOptions() {
  using Option = dds::ServiceOption;
  static const std::vector<Option> options = {
      Option::text("--port", "PORT",
                   "TCP port of the page, 0-65535 (0: any free port); default: the config's"),
      Option::text("--bind", "ADDRESS",
                   "Listen on ADDRESS (an IP address); default: the config's (127.0.0.1)"),
      Option::text("--www", "DIR",
                   "Serve the page from DIR; default: the config's, else the "
                   "installed one",
                   Option::Kind::Path),
      Option::text("--recordings", "DIR",
                   "The recorder's output directory, for the page's recording browser; "
                   "default: the config's recordings_dir",
                   Option::Kind::Path),
  };
  return options;
}

std::string defaultWwwDir() {
  const fs::path installed =
      fs::path(dds::executableDir()) / ".." / ".." / "share" / "hexapod" / "console" / "www";
  std::error_code ec;
  if (hasPage(installed.string())) return fs::weakly_canonical(installed, ec).string();
  return std::string(HEXAPOD_CONSOLE_SOURCE_WWW);
}

ConsoleSettings loadConsoleConfig(const dds::ServiceArgs& args, dds::ServiceContext& ctx) {
  auto f = loadTextProtoFile<config::ConsoleConfig>(args.config_file);
  const auto& m = f.message;
  const auto& w = f.where;
  ctx = dds::resolveContext("console", args, m.common(), w);
  ConsoleSettings s;
  w.check(!m.geometry_file().empty(), "geometry_file", "missing (the geometry the view draws)");
  s.geometry = loadGeometry(dds::resolvePath(args.config_file, m.geometry_file()));

  if (!m.bind_address().empty()) s.bind_address = m.bind_address();
  w.check(isAddress(s.bind_address), "bind_address",
          "'" + s.bind_address + "' is not an IP address (e.g. 127.0.0.1)");
  if (m.port() != 0) s.port = static_cast<int>(m.port());
  w.check(m.port() <= 65535, "port", "must be within 0..65535");
  if (m.stream_rate_hz() != 0) s.stream_rate_hz = m.stream_rate_hz();
  w.check(std::isfinite(s.stream_rate_hz) && s.stream_rate_hz >= 1 && s.stream_rate_hz <= 200,
          "stream_rate_hz", "must be within 1..200 Hz (0: the default, 30)");
  if (m.max_clients() != 0) s.max_clients = m.max_clients();
  w.check(s.max_clients <= 256, "max_clients", "must be within 1..256 (0: the default, 16)");
  if (m.health_stale_s() != 0) s.health_stale_s = m.health_stale_s();
  w.check(std::isfinite(s.health_stale_s) && s.health_stale_s > 0, "health_stale_s",
          "must be finite and > 0 s");
  if (m.command_valid_for_s() != 0) s.command_valid_for_s = m.command_valid_for_s();
  w.check(std::isfinite(s.command_valid_for_s) && s.command_valid_for_s > 0 &&
              s.command_valid_for_s <= 60,
          "command_valid_for_s", "must be within (0, 60] s");
  s.remote_view = m.remote_view();
  s.recordings_dir = m.recordings_dir();

  if (!m.www_dir().empty()) {
    s.www_dir = dds::resolvePath(args.config_file, m.www_dir());
    w.check(hasPage(s.www_dir), "www_dir", "no index.html in " + s.www_dir);
  }
  if (!m.javascript_dir().empty())
    s.javascript_dir = dds::resolvePath(args.config_file, m.javascript_dir());
  std::error_code ec;
  w.check(fs::is_directory(s.javascript_dir, ec), "javascript_dir",
          s.javascript_dir +
              " is not a directory (Debian's libjs-three and libjs-chart.js "
              "install to /usr/share/javascript)");

  // Command-line overrides.
  if (auto it = args.options.find("--port"); it != args.options.end()) {
    int p = -1;
    try {
      std::size_t used = 0;
      p = std::stoi(it->second, &used);
      if (used != it->second.size()) p = -1;
    } catch (const std::exception&) {
      p = -1;
    }
    if (p < 0 || p > 65535)
      throw dds::UsageError("--port " + it->second + ": must be a number within 0..65535");
    s.port = p;
  }
  if (auto it = args.options.find("--bind"); it != args.options.end()) {
    if (!isAddress(it->second))
      throw dds::UsageError("--bind " + it->second + ": not an IP address (e.g. 127.0.0.1)");
    s.bind_address = it->second;
  }
  if (auto it = args.options.find("--www"); it != args.options.end()) {
    if (!hasPage(it->second)) throw dds::UsageError("--www " + it->second + ": no index.html");
    s.www_dir = it->second;
  }
  if (auto it = args.options.find("--recordings"); it != args.options.end())
    s.recordings_dir = it->second;
  if (s.www_dir.empty()) s.www_dir = defaultWwwDir();
  if (!hasPage(s.www_dir))
    throw ConfigError(args.config_file, "no page to serve: no index.html in " + s.www_dir +
                                            " (set www_dir or --www)");
  return s;
}

}  // namespace hexapod::console
