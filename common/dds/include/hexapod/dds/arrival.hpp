#pragma once
// What a receiver knows of a loop sample without trusting the sender's stamps: when it arrived
// on this process's monotonic clock, and which DDS writer sent it (issue 13: ages are measured
// at the receiver, and a second writer on a loop topic is not heard while the first is alive).
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <chrono>
#include <cstddef>
#include <cstdint>

namespace hexapod::dds {

/// steady_clock, ns: the clock of every age a service judges.
inline std::int64_t steadyNs() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// A 64-bit id of the writer of a sample (FNV-1a of its 16-byte publication handle, the
/// writer's GUID); 0 is never returned.
inline std::uint64_t writerId(const eprosima::fastdds::dds::SampleInfo& info) noexcept {
  std::uint64_t h = 14695981039346656037ull;
  const auto& v = info.publication_handle.value;
  for (std::size_t i = 0; i < 16; ++i) {
    h ^= static_cast<std::uint8_t>(v[i]);
    h *= 1099511628211ull;
  }
  return h == 0 ? 1 : h;
}

}  // namespace hexapod::dds
