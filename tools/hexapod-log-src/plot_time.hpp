#pragma once
// What a plot's axes show: the sample time on x (the sample's source time, or the simulated
// time of a lockstep run, not when the recorder received it) and display units on y.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "commands.hpp"

namespace hexapod::log {

enum class TimeBase { Auto, Source, Sim, Reception };
TimeBase parseTimeBase(const std::string& name);  // auto|source|sim|reception, else UsageError
std::string timeBaseName(TimeBase b);             // "source time", "simulated time", ...

// Sample times of one topic, in s from the first sample asked for.
class SampleClock {
 public:
  // Auto: simulated time when the recording is of a lockstep simulation (its
  // hexapod/sim/SensorReadings say so) and the topic's samples can be placed on it, else the
  // source time.
  SampleClock(Recording& rec, const telemetry::TypeDecoder& dec, TimeBase requested);
  TimeBase base() const { return base_; }
  // NaN when the sample has no time of this base (why() says why).
  double seconds(const pb::Sample& s, const std::vector<telemetry::FieldValue>& values);
  const std::string& why() const { return why_; }

 private:
  TimeBase base_;
  bool has_sim_field_ = false, has_header_time_ = false, has_seq_ = false;
  std::map<std::uint64_t, std::int64_t> sim_ns_by_step_;  // from hexapod/sim/SensorReadings
  bool origin_set_ = false;
  std::int64_t origin_ns_ = 0;
  std::string why_;
};

// --unit: one length unit and one angle unit of the project's unit grammar (hexapod::cli: mm,
// urad, arcsec, ...); a unit left out is chosen per panel from the span of its values.
struct UnitChoice {
  std::string length, angle;
};
UnitChoice parseUnits(const std::vector<std::string>& units);  // UsageError for others

struct DisplayUnit {
  std::string name;     // "mm", "urad/s"; "" when the field has no unit
  double factor = 1.0;  // display value = SI value * factor
};
// The unit a field of SI unit `si` ("m", "m/s", "rad", "N", ...) is shown in.
DisplayUnit displayUnit(const std::string& si, const std::vector<double>& values,
                        const UnitChoice& choice);

}  // namespace hexapod::log
