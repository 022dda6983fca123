#include "units.hpp"

#include <charconv>
#include <cmath>

namespace hexapod::ctl {

namespace {
struct Unit {
  const char* name;
  Dimension dim;
  double factor;
};
constexpr Unit kUnits[] = {
    {"m", Dimension::Length, 1.0},           {"mm", Dimension::Length, 1e-3},
    {"um", Dimension::Length, 1e-6},         {"rad", Dimension::Angle, 1.0},
    {"mrad", Dimension::Angle, 1e-3},        {"urad", Dimension::Angle, 1e-6},
    {"deg", Dimension::Angle, M_PI / 180.0}, {"arcsec", Dimension::Angle, M_PI / (180.0 * 3600.0)},
};

// Longest prefix of `s` that std::from_chars reads as a number ("+" allowed in front).
std::size_t numberPrefix(std::string_view s, double& v) {
  std::size_t skip = (!s.empty() && s[0] == '+') ? 1 : 0;
  if (skip && s.size() > 1 && s[1] == '-') return 0;
  const char* b = s.data() + skip;
  const auto r = std::from_chars(b, s.data() + s.size(), v);
  if (r.ec != std::errc()) return 0;
  return static_cast<std::size_t>(r.ptr - s.data());
}
}  // namespace

bool unitFactor(std::string_view unit, Dimension dim, double& factor) {
  for (const auto& u : kUnits)
    if (u.dim == dim && unit == u.name) {
      factor = u.factor;
      return true;
    }
  return false;
}

const char* unitList(Dimension dim) {
  return dim == Dimension::Length ? "m, mm, um" : "rad, mrad, urad, deg, arcsec";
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
  double v = 0;
  const std::size_t n = numberPrefix(text, v);
  if (n == 0) throw UsageError(who + ": not a number");
  // from_chars reads "inf" and "nan"; neither is a position.
  if (!std::isfinite(v)) throw UsageError(who + ": not a finite number");
  std::string_view unit = text.substr(n);
  const char* rate[] = {"", "/s", "/s^2", "/s^3"};
  const std::string want = std::string("unit (") + unitList(dim) + ")" + rate[per_s];
  if (unit.empty()) {
    if (v == 0) return 0.0;
    throw UsageError(who + ": missing unit, expected a " + want);
  }
  if (per_s > 0) {
    const std::string p = "/s" + (per_s > 1 ? std::to_string(per_s) : std::string());
    const std::string q = per_s > 1 ? "/s^" + std::to_string(per_s) : p;
    if (unit.size() > q.size() && unit.substr(unit.size() - q.size()) == q)
      unit.remove_suffix(q.size());
    else if (unit.size() > p.size() && unit.substr(unit.size() - p.size()) == p)
      unit.remove_suffix(p.size());
    else
      throw UsageError(who + ": expected a " + want);
  }
  double f = 0;
  if (!unitFactor(unit, dim, f)) {
    const Dimension other = dim == Dimension::Length ? Dimension::Angle : Dimension::Length;
    double g = 0;
    if (unitFactor(unit, other, g))
      throw UsageError(who + ": '" + std::string(unit) + "' is " +
                       (other == Dimension::Angle ? "an angle" : "a length") + ", expected a " +
                       want);
    throw UsageError(who + ": unknown unit '" + std::string(unit) + "', expected a " + want);
  }
  return v * f;
}

}  // namespace hexapod::ctl
