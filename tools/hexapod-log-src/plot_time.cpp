// Plot axes: sample times (source, simulated, reception) and display units.
#include "plot_time.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "hexapod/cli/quantity.hpp"

namespace hexapod::log {

namespace {

constexpr const char* kSimReadings = "hexapod/sim/SensorReadings";

const telemetry::FieldValue* value(const std::vector<telemetry::FieldValue>& values,
                                   const char* path) {
  for (const auto& v : values) {
    if (v.path == path) return &v;
  }
  return nullptr;
}

bool hasColumn(const telemetry::TypeDecoder& dec, const char* name) {
  for (const auto& c : dec.columns()) {
    if (c.name == name) return true;
  }
  return false;
}

}  // namespace

TimeBase parseTimeBase(const std::string& name) {
  if (name == "auto") return TimeBase::Auto;
  if (name == "source") return TimeBase::Source;
  if (name == "sim") return TimeBase::Sim;
  if (name == "reception") return TimeBase::Reception;
  throw UsageError("--time " + name + ": accepted are auto, source, sim, reception");
}

std::string timeBaseName(TimeBase b) {
  switch (b) {
    case TimeBase::Source:
      return "source time";
    case TimeBase::Sim:
      return "simulated time";
    case TimeBase::Reception:
      return "reception time";
    case TimeBase::Auto:
      break;
  }
  return "auto";
}

SampleClock::SampleClock(Recording& rec, const telemetry::TypeDecoder& dec, TimeBase requested)
    : base_(requested) {
  has_sim_field_ = hasColumn(dec, "sim_time_ns");
  has_header_time_ = hasColumn(dec, "header.source_time_ns");
  has_seq_ = hasColumn(dec, "header.source_seq");
  if (base_ == TimeBase::Source || base_ == TimeBase::Reception) return;
  // The simulator's readings give the simulated time of each step and whether it ran in
  // lockstep; every loop topic carries the step it descends from as header.source_seq.
  bool lockstep = false;
  const telemetry::TypeDecoder* sim = nullptr;
  std::vector<telemetry::FieldValue> values;
  rec.forEachSample(
      TimeRange{}, [](const std::string& topic) { return topic == kSimReadings; },
      [&](const pb::Sample& s, double) {
        if (!sim && !(sim = rec.decoder(s.type_name()))) return false;
        try {
          sim->decode(reinterpret_cast<const std::uint8_t*>(s.payload().data()), s.payload().size(),
                      values);
        } catch (const std::exception&) {
          return true;
        }
        const auto* step = value(values, "header.source_seq");
        const auto* t = value(values, "sim_time_ns");
        const auto* ls = value(values, "lockstep");
        if (ls && ls->value.u) lockstep = true;
        if (step && t) sim_ns_by_step_[step->value.u] = static_cast<std::int64_t>(t->value.u);
        return true;
      });
  const bool placeable = has_sim_field_ || (has_seq_ && !sim_ns_by_step_.empty());
  if (base_ == TimeBase::Auto) {
    base_ = lockstep && placeable ? TimeBase::Sim : TimeBase::Source;
  } else if (!placeable) {
    throw std::runtime_error(fmt::format(
        "--time sim: {} has no sim_time_ns and {}", dec.typeName(),
        has_seq_ ? fmt::format("the recording has no {} to map its header.source_seq", kSimReadings)
                 : "no header.source_seq"));
  }
}

double SampleClock::seconds(const pb::Sample& s, const std::vector<telemetry::FieldValue>& values) {
  std::int64_t ns = 0;
  switch (base_) {
    case TimeBase::Reception:
      ns = s.reception_ns();
      break;
    case TimeBase::Source: {
      const auto* h = has_header_time_ ? value(values, "header.source_time_ns") : nullptr;
      // The header's source time is the sensor reading the sample descends from; without
      // one, the DDS source timestamp (when the writer wrote it).
      ns = h && h->value.u ? static_cast<std::int64_t>(h->value.u) : s.source_ns();
      break;
    }
    case TimeBase::Sim:
    case TimeBase::Auto: {
      if (const auto* t = has_sim_field_ ? value(values, "sim_time_ns") : nullptr) {
        ns = static_cast<std::int64_t>(t->value.u);
        break;
      }
      const auto* step = value(values, "header.source_seq");
      auto it = step ? sim_ns_by_step_.find(step->value.u) : sim_ns_by_step_.end();
      if (it == sim_ns_by_step_.end()) {
        why_ = fmt::format("a step that {} does not hold, e.g. header.source_seq {}", kSimReadings,
                           step ? step->value.u : 0);
        return NAN;
      }
      ns = it->second;
      break;
    }
  }
  if (!origin_set_) {
    origin_set_ = true;
    origin_ns_ = ns;
  }
  return static_cast<double>(ns - origin_ns_) * 1e-9;
}

UnitChoice parseUnits(const std::vector<std::string>& units) {
  using cli::Dimension;
  UnitChoice c;
  for (const auto& u : units) {
    double f = 0;
    const bool length = cli::unitFactor(u, Dimension::Length, f);
    if (!length && !cli::unitFactor(u, Dimension::Angle, f)) {
      throw UsageError(fmt::format("--unit {}: accepted are {} (lengths) and {} (angles)", u,
                                   cli::unitList(Dimension::Length),
                                   cli::unitList(Dimension::Angle)));
    }
    std::string& slot = length ? c.length : c.angle;
    if (!slot.empty() && slot != u)
      throw UsageError(
          fmt::format("--unit {}: a unit of that kind is already given ({})", u, slot));
    slot = u;
  }
  return c;
}

DisplayUnit displayUnit(const std::string& si, const std::vector<double>& values,
                        const UnitChoice& choice) {
  const bool length = si == "m" || si.rfind("m/", 0) == 0;
  const bool angle = si == "rad" || si.rfind("rad/", 0) == 0;
  if (!length && !angle) return {si, 1.0};
  const std::string rest = si.substr(length ? 1 : 3);  // "/s", "/s^2" or ""
  std::string name = length ? choice.length : choice.angle;
  if (name.empty()) {
    // Chosen so a millimetre move reads in mm and a micrometre one in um, not in metres.
    double lo = INFINITY, hi = -INFINITY;
    for (double v : values) {
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    }
    double size = hi > lo ? hi - lo : std::max(std::fabs(lo), std::fabs(hi));
    if (!std::isfinite(size)) size = 0;
    if (length) name = size < 1e-3 ? "um" : size < 10 ? "mm" : "m";
    if (angle) name = size < 1e-2 ? "urad" : "deg";
  }
  double f = 1.0;
  cli::unitFactor(name, length ? cli::Dimension::Length : cli::Dimension::Angle, f);
  return {name + rest, 1.0 / f};
}

}  // namespace hexapod::log
