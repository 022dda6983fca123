#pragma once
// hexapod-bench faults: fuzzed_loop_samples' second writer.
#include <cstdint>

namespace hexapod::bench::faults {

class FaultSystem;

struct FuzzCounts {
  std::uint64_t setpoint = 0, state = 0, command = 0;
};

/// For `seconds` (wall), about once a millisecond each: a garbage Setpoint, PlatformState and
/// ActuatorCommand from this bench's own writers on the loop topics, next to the real ones:
/// NaN, inf, huge and random values, a plausible pose 1 mm off, sequences old, current and
/// far in the future. Seeded: the same garbage every run. The setpoints carry move_id
/// kFuzzMoveId (observer.hpp), which the services ignore and the observer uses to tell them from
/// the plan.
FuzzCounts fuzzLoopTopics(FaultSystem& sys, double seconds);

}  // namespace hexapod::bench::faults
