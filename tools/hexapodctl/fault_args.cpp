// `hexapodctl fault ...`: the words after `fault` to a SimFault (kind, channel, SI value).
#include "args.hpp"

#include <fmt/format.h>

#include <cmath>

namespace hexapod::ctl {

namespace {

using cli::Dimension;

constexpr const char* kFaultWords =
    "sensor stuck|drop CH, sensor jump CH LENGTH, sensor noise CH SIGMA, sensor drift CH "
    "LENGTH/s, actuator dead CH, actuator saturated CH FORCE, actuator partial CH GAIN, clear "
    "CH|all (CH: 1..6)";

// Channel 1..6 as the papers number the legs; the topic counts from 0.
unsigned parseChannel(const std::string& w) {
  double v = 0;
  if (!cli::parseNumber(w, v) || v != std::floor(v) || v < 1 || v > 6)
    throw UsageError(fmt::format("channel '{}': expected 1..6", w));
  return static_cast<unsigned>(v) - 1;
}

// 0..1 or a percentage 0%..100%.
double parseGain(const std::string& w) {
  double v = 0;
  const bool percent = !w.empty() && w.back() == '%';
  if (!cli::parseNumber(percent ? w.substr(0, w.size() - 1) : w, v) || v < 0 ||
      v > (percent ? 100 : 1))
    throw UsageError(fmt::format("gain '{}': expected 0..1 or 0%..100%", w));
  return percent ? v / 100 : v;
}

}  // namespace

const char* faultUsage() { return kFaultWords; }

FaultSpec parseFault(const std::vector<std::string>& w) {
  struct Kind {
    const char* group;
    const char* name;
    msg::SimFaultKind kind;
    const char* value;  // what the value is, nullptr: none
  };
  static const Kind kinds[] = {
      {"sensor", "stuck", msg::FAULT_SENSOR_STUCK, nullptr},
      {"sensor", "drop", msg::FAULT_SENSOR_DROP, nullptr},
      {"sensor", "jump", msg::FAULT_SENSOR_JUMP, "LENGTH (offset, e.g. 5um)"},
      {"sensor", "noise", msg::FAULT_SENSOR_NOISE, "SIGMA (a length, rms, e.g. 1um)"},
      {"sensor", "drift", msg::FAULT_SENSOR_DRIFT, "RATE (a length per second, e.g. 10um/s)"},
      {"actuator", "dead", msg::FAULT_ACTUATOR_DEAD, nullptr},
      {"actuator", "saturated", msg::FAULT_ACTUATOR_SATURATED, "FORCE (e.g. 20kN)"},
      {"actuator", "partial", msg::FAULT_ACTUATOR_PARTIAL, "GAIN (0..1 or 0%..100%)"},
  };
  if (w.empty()) throw UsageError(fmt::format("fault: say which: {}", kFaultWords));
  FaultSpec f;
  if (w[0] == "clear") {
    if (w.size() != 2)
      throw UsageError("fault clear: expected one channel 1..6 or 'all', e.g. fault clear 3");
    f.kind = msg::FAULT_NONE;
    f.channel = w[1] == "all" ? 6 : parseChannel(w[1]);
    return f;
  }
  if (w[0] != "sensor" && w[0] != "actuator")
    throw UsageError(
        fmt::format("fault '{}': expected sensor, actuator or clear ({})", w[0], kFaultWords));
  if (w.size() < 2)
    throw UsageError(fmt::format("fault {}: say which fault ({})", w[0], kFaultWords));
  const Kind* k = nullptr;
  std::string names;
  for (const auto& c : kinds) {
    if (w[0] != c.group) continue;
    names += std::string(names.empty() ? "" : ", ") + c.name;
    if (w[1] == c.name) k = &c;
  }
  if (!k) throw UsageError(fmt::format("fault {} '{}': expected one of {}", w[0], w[1], names));
  const std::string usage = fmt::format("fault {} {} CH{}{}", k->group, k->name,
                                        k->value ? " " : "", k->value ? k->value : "");
  const std::size_t want = k->value ? 4 : 3;
  if (w.size() != want)
    throw UsageError(fmt::format("{}: expected {} argument{} after '{} {}' (CH 1..6)", usage,
                                 want - 2, want == 3 ? "" : "s", k->group, k->name));
  f.kind = k->kind;
  f.channel = parseChannel(w[2]);
  switch (k->kind) {
    case msg::FAULT_SENSOR_JUMP:
      f.value = cli::parseQuantity(w[3], Dimension::Length, 0, w[3]);
      break;
    case msg::FAULT_SENSOR_NOISE:
      f.value = cli::parseQuantity(w[3], Dimension::Length, 0, w[3]);
      if (f.value < 0) throw UsageError(fmt::format("sigma '{}': cannot be negative", w[3]));
      break;
    case msg::FAULT_SENSOR_DRIFT:
      f.value = cli::parseQuantity(w[3], Dimension::Length, 1, w[3]);
      break;
    case msg::FAULT_ACTUATOR_SATURATED:
      f.value = cli::parseQuantity(w[3], Dimension::Force, 0, w[3]);
      break;
    case msg::FAULT_ACTUATOR_PARTIAL:
      f.value = parseGain(w[3]);
      break;
    default:
      break;
  }
  return f;
}

std::string faultText(const FaultSpec& f) {
  const std::string ch =
      f.channel == 6 ? "every channel" : fmt::format("channel {}", f.channel + 1);
  switch (f.kind) {
    case msg::FAULT_NONE:
      return "clear " + ch;
    case msg::FAULT_SENSOR_STUCK:
      return "sensor stuck, " + ch;
    case msg::FAULT_SENSOR_DROP:
      return "sensor drop, " + ch;
    case msg::FAULT_SENSOR_JUMP:
      return fmt::format("sensor jump, {}: {:.6g} um", ch, f.value * 1e6);
    case msg::FAULT_SENSOR_NOISE:
      return fmt::format("sensor noise, {}: {:.6g} um rms", ch, f.value * 1e6);
    case msg::FAULT_SENSOR_DRIFT:
      return fmt::format("sensor drift, {}: {:.6g} um/s", ch, f.value * 1e6);
    case msg::FAULT_ACTUATOR_DEAD:
      return "actuator dead, " + ch;
    case msg::FAULT_ACTUATOR_SATURATED:
      return fmt::format("actuator saturated, {}: {:.6g} N", ch, f.value);
    case msg::FAULT_ACTUATOR_PARTIAL:
      return fmt::format("actuator partial, {}: gain {:.6g}", ch, f.value);
  }
  return "unknown fault";
}

}  // namespace hexapod::ctl
