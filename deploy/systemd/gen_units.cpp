// Build-time generator of a service's systemd unit (deploy/systemd/CMakeLists.txt): fills
// hexapod-service.service.in with the service's name and role and, from its config's common
// block (read with the real schema, the service's own fields skipped), LimitRTPRIO from
// realtime_priority and CPUAffinity from cpus.
//   hexapod-gen-unit --template IN --config PBTXT --service NAME --role ROLE --out FILE
//                    [--set KEY=VALUE]...   (further @KEY@ substitutions; EXECUTABLE and UNIT
//                    default to NAME)
#include "hexapod/config/text_proto.hpp"
#include "service_common.pb.h"

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

int main(int argc, char** argv) try {
  std::map<std::string, std::string> opt, subst;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--set") {
      const auto eq = v.find('=');
      if (eq == std::string::npos) throw std::runtime_error("--set wants KEY=VALUE, got " + v);
      // "\n" (backslash, n) in a value is a line break: CMake passes no newline through.
      std::string value = v.substr(eq + 1);
      for (std::size_t p; (p = value.find("\\n")) != std::string::npos;) value.replace(p, 2, "\n");
      subst[v.substr(0, eq)] = value;
    } else {
      opt[k.substr(2)] = v;
    }
  }
  for (const char* k : {"template", "config", "service", "role", "out"})
    if (!opt.count(k)) {
      std::fprintf(stderr, "hexapod-gen-unit: --%s missing\n", k);
      return 2;
    }

  hexapod::config::ServiceCommonOnly m;
  hexapod::loadTextProtoPart(opt["config"], m);  // the service's own fields are skipped
  const auto& c = m.common();
  subst["SERVICE"] = opt["service"];
  // The executable and the unit's name are the service's unless --set says otherwise (the
  // console: config console.pbtxt, executable hexapod-console, unit hexapod-console.service).
  subst.emplace("EXECUTABLE", opt["service"]);
  subst.emplace("UNIT", opt["service"]);
  subst["ROLE"] = opt["role"];
  subst["RTPRIO"] = std::to_string(c.realtime_priority());
  std::string cpus;
  for (int i = 0; i < c.cpus_size(); ++i) cpus += (i ? " " : "") + std::to_string(c.cpus(i));
  // Placed from exec on, before any thread exists; the service pins itself to the same CPUs
  // from its installed config at start, which wins when that file was edited since.
  subst["CPU_AFFINITY"] = cpus.empty() ? "# CPUAffinity: none (the config's common.cpus is empty)"
                                       : "CPUAffinity=" + cpus;

  std::string text = readFile(opt["template"]), out;
  for (std::size_t i = 0; i < text.size();) {
    const auto a = text.find('@', i);
    const auto b = a == std::string::npos ? a : text.find('@', a + 1);
    if (b == std::string::npos) {
      out += text.substr(i);
      break;
    }
    const std::string key = text.substr(a + 1, b - a - 1);
    const auto it = subst.find(key);
    if (it == subst.end())
      throw std::runtime_error(opt["template"] + ": no value for @" + key + "@");
    out += text.substr(i, a - i) + it->second;
    i = b + 1;
  }
  std::ofstream(opt["out"]) << out;
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "hexapod-gen-unit: %s\n", e.what());
  return 1;
}
