#include "hexapod/telemetry/gaps.hpp"

#include <cstdio>

namespace hexapod::telemetry {

SequenceObservation GapTracker::observe(const std::string& writer_guid, std::uint64_t sequence) {
  SequenceObservation obs;
  auto [it, inserted] = writers_.try_emplace(writer_guid);
  WriterSequenceState& w = it->second;
  if (inserted) {
    obs.first = true;
    w.first = w.last = sequence;
    w.received = 1;
    return obs;
  }
  ++w.received;
  if (sequence <= w.last) {
    obs.out_of_order = true;
    ++w.out_of_order;
    return obs;
  }
  if (sequence != w.last + 1) {
    obs.missing_from = w.last + 1;
    obs.missing = sequence - w.last - 1;
    ++w.gaps;
    w.missing += obs.missing;
  }
  w.last = sequence;
  return obs;
}

std::uint64_t GapTracker::totalMissing() const {
  std::uint64_t n = 0;
  for (const auto& [g, w] : writers_) n += w.missing;
  return n;
}

std::uint64_t GapTracker::totalGaps() const {
  std::uint64_t n = 0;
  for (const auto& [g, w] : writers_) n += w.gaps;
  return n;
}

std::string guidToString(const std::string& g) {
  if (g.size() != 16) return "<guid of " + std::to_string(g.size()) + " bytes>";
  std::string s;
  char buf[8];
  for (int i = 0; i < 12; ++i) {
    std::snprintf(buf, sizeof buf, i ? ".%02x" : "%02x", static_cast<unsigned char>(g[i]));
    s += buf;
  }
  s += "|";
  for (int i = 12; i < 16; ++i) {
    std::snprintf(buf, sizeof buf, i > 12 ? ".%x" : "%x", static_cast<unsigned char>(g[i]));
    s += buf;
  }
  return s;
}

}  // namespace hexapod::telemetry
