#include "hexapod/telemetry/value.hpp"

#include <array>
#include <charconv>
#include <utility>

namespace hexapod::telemetry {

double Value::asDouble() const {
  switch (kind) {
    case Kind::Int:
    case Kind::Enum:
      return static_cast<double>(i);
    case Kind::UInt:
      return static_cast<double>(u);
    case Kind::Bool:
      return u ? 1.0 : 0.0;
    case Kind::Float32:
    case Kind::Float64:
      return d;
    case Kind::String:
      return 0.0;
  }
  return 0.0;
}

std::string Value::text() const {
  char buf[64];
  switch (kind) {
    case Kind::Int:
      return std::to_string(i);
    case Kind::UInt:
      return std::to_string(u);
    case Kind::Bool:
      return u ? "true" : "false";
    case Kind::Float32: {
      auto r = std::to_chars(buf, buf + sizeof buf, static_cast<float>(d));
      return std::string(buf, r.ptr);
    }
    case Kind::Float64: {
      auto r = std::to_chars(buf, buf + sizeof buf, d);
      return std::string(buf, r.ptr);
    }
    case Kind::String:
    case Kind::Enum:
      return s;
  }
  return {};
}

std::string unitFromFieldName(std::string_view name) {
  // Longest suffixes first: "_radps2" must not be read as "_s" or "_radps".
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 12> kSuffixes{
      {{"_radps2", "rad/s^2"},
       {"_radps3", "rad/s^3"},
       {"_radps", "rad/s"},
       {"_mps2", "m/s^2"},
       {"_mps3", "m/s^3"},
       {"_mps", "m/s"},
       {"_rad", "rad"},
       {"_ns", "ns"},
       {"_hz", "Hz"},
       {"_m", "m"},
       {"_n", "N"},
       {"_s", "s"}}};
  for (const auto& [suffix, unit] : kSuffixes) {
    if (name.size() > suffix.size() && name.substr(name.size() - suffix.size()) == suffix) {
      return std::string(unit);
    }
  }
  return {};
}

}  // namespace hexapod::telemetry
