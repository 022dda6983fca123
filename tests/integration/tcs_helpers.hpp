#pragma once
// Helpers of the TCS-interface integration tests: run hexapodctl as a process (as a person or
// a script would), read fields of its --json status, watch HexapodStatus in the test itself.
#include "system_fixture.hpp"

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <mutex>
#include <string>
#include <vector>

namespace hexapod::test {

struct CtlResult {
  int code = -1;    ///< exit code
  std::string out;  ///< stdout + stderr
};

/// Runs build/bin/hexapodctl on `domain` with `args` and waits for it.
inline CtlResult hexapodctl(int domain, const std::string& args) {
  // fmt rather than a chain of operator+: GCC 12 warns (-Warray-bounds, a known false positive)
  // on the inlined concatenation, and warnings are errors.
  const std::string cmd =
      fmt::format("{}/hexapodctl --domain {} --profile {}/qos/single_host.xml {} 2>&1",
                  HEXAPOD_BIN_DIR, domain, HEXAPOD_DEPLOY_DIR_FOR_TESTS, args);
  CtlResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) r.out += buf;
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return r;
}

/// hexapodctl for a command that needs the loop closed. On this shared 2-core VM a scheduler
/// stall can trip the controller's stale-input fault (its correct safe state, not the
/// interface under test; seen under parallel builds): then clear the fault, enable again and
/// retry, up to 3 times, saying so.
inline CtlResult hexapodctlEnabled(int domain, const std::string& args) {
  for (int attempt = 0;; ++attempt) {
    CtlResult r = hexapodctl(domain, args);
    const bool fault = (r.code == 1 && r.out.find("in FAULT") != std::string::npos) ||
                       (r.code == 5 && r.out.find("fault:") != std::string::npos);
    if (!fault || attempt == 3) return r;
    WARN("controller fault during '" << args << "' (" << r.out << "): clear, enable, retry");
    hexapodctl(domain, "clear");
    hexapodctl(domain, "enable");
  }
}

/// The value of `"key":` in a flat or nested JSON text (first occurrence), as text.
inline std::string jsonField(const std::string& json, const std::string& key) {
  const auto k = json.find("\"" + key + "\":");
  if (k == std::string::npos) return {};
  auto b = k + key.size() + 3;
  if (json[b] == '"') return json.substr(b + 1, json.find('"', b + 1) - b - 1);
  int depth = 0;
  auto e = b;
  for (; e < json.size(); ++e) {
    const char c = json[e];
    if (c == '[' || c == '{')
      ++depth;
    else if (c == ']' || c == '}') {
      if (depth == 0) break;
      if (--depth == 0) {
        ++e;
        break;
      }
    } else if (c == ',' && depth == 0)
      break;
  }
  return json.substr(b, e - b);
}

/// Element i of a JSON number array "[a,b,c]".
inline double jsonIndex(const std::string& arr, int i) {
  std::size_t p = arr.find('[');
  for (int k = 0; k < i && p != std::string::npos; ++k) p = arr.find(',', p + 1);
  return p == std::string::npos ? NAN : std::strtod(arr.c_str() + p + 1, nullptr);
}

/// Status samples seen by the test's own participant.
struct StatusWatch {
  std::mutex m;
  std::vector<msg::HexapodStatus> seen;
  std::unique_ptr<dds::Reader<msg::HexapodStatus>> reader;
  explicit StatusWatch(dds::Node& node, const char* qos_kind = dds::qos::kStatus)
      : reader(node.reader<msg::HexapodStatus>(
            dds::topic::kHexapodStatus, qos_kind,
            [this](const msg::HexapodStatus& s, const dds::fdds::SampleInfo&) {
              std::lock_guard<std::mutex> l(m);
              seen.push_back(s);
            })) {}
  std::optional<msg::HexapodStatus> latest() {
    std::lock_guard<std::mutex> l(m);
    if (seen.empty()) return std::nullopt;
    return seen.back();
  }
  bool sawState(msg::HexapodState st) {
    std::lock_guard<std::mutex> l(m);
    for (const auto& s : seen)
      if (s.state() == st) return true;
    return false;
  }
};

inline double translationDistance(const msg::PlatformState& a, const msg::PlatformState& b) {
  return difference(toPose(a.pose()), toPose(b.pose())).head<3>().norm();
}
inline double rotationDistance(const msg::PlatformState& a, const msg::PlatformState& b) {
  return difference(toPose(a.pose()), toPose(b.pose())).tail<3>().norm();
}

}  // namespace hexapod::test
