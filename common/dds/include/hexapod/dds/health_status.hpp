#pragma once
// What a service's per-cycle logic wants its Health to say, without DDS: the cycle classes
// (services/*/..._cycle.hpp) return one per sample and the service hands it to
// ServiceHealth::set, which only compares when nothing changed. `text` points into storage
// of the cycle class that is rewritten only at a change (never a string per sample).
#include <hexapod/idl/Health.h>

#include <cstdint>
#include <string_view>

namespace hexapod::dds {

struct HealthStatus {
  msg::LifecycleState state = msg::STATE_STANDBY;
  msg::HealthReason reason = msg::REASON_NONE;
  std::uint32_t error_code = 0;
  std::string_view text;  ///< empty: the reason's own text
};

}  // namespace hexapod::dds
