#include "hexapod/cli/quantity.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace hexapod::cli {

namespace {
struct Unit {
  const char* name;
  Dimension dim;
  double factor;
};
constexpr double kDeg = M_PI / 180.0;
constexpr Unit kUnits[] = {
    {"m", Dimension::Length, 1.0},
    {"mm", Dimension::Length, 1e-3},
    {"um", Dimension::Length, 1e-6},
    {"nm", Dimension::Length, 1e-9},
    {"rad", Dimension::Angle, 1.0},
    {"mrad", Dimension::Angle, 1e-3},
    {"urad", Dimension::Angle, 1e-6},
    {"deg", Dimension::Angle, kDeg},
    {"arcmin", Dimension::Angle, kDeg / 60.0},
    {"arcsec", Dimension::Angle, kDeg / 3600.0},
    {"s", Dimension::Time, 1.0},
    {"ms", Dimension::Time, 1e-3},
    {"us", Dimension::Time, 1e-6},
    {"min", Dimension::Time, 60.0},
    {"h", Dimension::Time, 3600.0},
    {"Hz", Dimension::Frequency, 1.0},
    {"kHz", Dimension::Frequency, 1e3},
    {"N", Dimension::Force, 1.0},
    {"kN", Dimension::Force, 1e3},
    {"kg", Dimension::Mass, 1.0},
    {"t", Dimension::Mass, 1e3},
};

// Longest prefix of `s` that std::from_chars reads as a number ("+" allowed in front).
std::size_t numberPrefix(std::string_view s, double& v) {
  const std::size_t skip = (!s.empty() && s[0] == '+') ? 1 : 0;
  if (skip && s.size() > 1 && s[1] == '-') return 0;
  const char* b = s.data() + skip;
  const auto r = std::from_chars(b, s.data() + s.size(), v);
  if (r.ec != std::errc()) return 0;
  return static_cast<std::size_t>(r.ptr - s.data());
}

const Unit* findUnit(std::string_view name) {
  for (const auto& u : kUnits)
    if (name == u.name) return &u;
  return nullptr;
}

// Strips the "/s", "/s^n" or "/sn" rate suffix of `unit`; false when it is not there.
bool stripRate(std::string_view& unit, int per_s) {
  const std::string p = "/s" + (per_s > 1 ? std::to_string(per_s) : std::string());
  const std::string q = per_s > 1 ? "/s^" + std::to_string(per_s) : p;
  for (const std::string& suffix : {q, p})
    if (unit.size() > suffix.size() && unit.substr(unit.size() - suffix.size()) == suffix) {
      unit.remove_suffix(suffix.size());
      return true;
    }
  return false;
}
}  // namespace

const char* dimensionName(Dimension dim) {
  switch (dim) {
    case Dimension::Length:
      return "a length";
    case Dimension::Angle:
      return "an angle";
    case Dimension::Time:
      return "a time";
    case Dimension::Frequency:
      return "a frequency";
    case Dimension::Force:
      return "a force";
    case Dimension::Mass:
      return "a mass";
  }
  return "a quantity";
}

bool unitFactor(std::string_view unit, Dimension dim, double& factor) {
  const Unit* u = findUnit(unit);
  if (u == nullptr || u->dim != dim) return false;
  factor = u->factor;
  return true;
}

std::string unitList(Dimension dim) {
  std::string out;
  for (const auto& u : kUnits)
    if (u.dim == dim) {
      if (!out.empty()) out += ", ";
      out += u.name;
    }
  return out;
}

bool parseNumber(std::string_view text, double& value) {
  double v = 0;
  const std::size_t n = numberPrefix(text, v);
  if (n == 0 || n != text.size() || !std::isfinite(v)) return false;
  value = v;
  return true;
}

double parseQuantity(std::string_view text, Dimension dim, int per_s, std::string_view token) {
  const std::string who = "'" + std::string(token.empty() ? text : token) + "'";
  static const char* const kRate[] = {"", "/s", "/s^2", "/s^3"};
  if (per_s < 0 || per_s > 3) throw std::logic_error("parseQuantity: per_s must be 0..3");
  const std::string want = std::string(dimensionName(dim)) + kRate[per_s] + " with a unit (" +
                           unitList(dim) + ")" + kRate[per_s];
  double v = 0;
  const std::size_t n = numberPrefix(text, v);
  if (n == 0) throw QuantityError(who + ": not a number, expected " + want);
  // from_chars reads "inf" and "nan"; neither is a position or a time.
  if (!std::isfinite(v)) throw QuantityError(who + ": not a finite number");
  std::string_view unit = text.substr(n);
  if (unit.empty()) {
    if (v == 0) return 0.0;
    throw QuantityError(who + ": missing unit, expected " + want);
  }
  if (per_s > 0 && !stripRate(unit, per_s)) throw QuantityError(who + ": expected " + want);
  const Unit* u = findUnit(unit);
  if (u == nullptr)
    throw QuantityError(who + ": unknown unit '" + std::string(unit) + "', expected " + want);
  if (u->dim != dim)
    throw QuantityError(who + ": '" + std::string(unit) + "' is " + dimensionName(u->dim) +
                        " unit, expected " + want);
  return v * u->factor;
}

std::array<double, 6> parsePose(std::string_view text) {
  static const char* const kAxes[] = {"x", "y", "z", "rx", "ry", "rz"};
  std::array<double, 6> pose{};
  std::size_t start = 0;
  for (int i = 0; i < 6; ++i) {
    const std::size_t comma = text.find(',', start);
    const bool last = i == 5;
    if (!last && comma == std::string_view::npos)
      throw QuantityError("'" + std::string(text) +
                          "': expected six values x,y,z,rx,ry,rz (lengths then angles, each with "
                          "its unit, e.g. 10mm,0,0,0,0,5arcsec), got " +
                          std::to_string(i + 1));
    if (last && comma != std::string_view::npos)
      throw QuantityError("'" + std::string(text) +
                          "': more than six values, expected x,y,z,rx,ry,rz");
    const std::string_view part = text.substr(start, last ? std::string_view::npos : comma - start);
    const std::string token = std::string(kAxes[i]) + "=" + std::string(part);
    pose[static_cast<std::size_t>(i)] =
        parseQuantity(part, i < 3 ? Dimension::Length : Dimension::Angle, 0, token);
    start = comma + 1;
  }
  return pose;
}

std::string formatQuantity(double si, Dimension dim, std::string_view unit, int digits) {
  double f = 0;
  if (!unitFactor(unit, dim, f))
    throw QuantityError("'" + std::string(unit) + "' is not " + dimensionName(dim) + " unit (" +
                        unitList(dim) + ")");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, si / f);
  return std::string(buf) + std::string(unit);
}

}  // namespace hexapod::cli
