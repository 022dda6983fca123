#pragma once
// Per-writer sequence tracking: DDS writer sequence numbers of one writer must arrive as
// n, n+1, n+2, ... ; a jump is a gap (samples the recorder never got).
#include <cstdint>
#include <string>
#include <unordered_map>

namespace hexapod::telemetry {

struct SequenceObservation {
  bool first = false;              // first sample seen from this writer
  std::uint64_t missing_from = 0;  // first missing sequence number (valid if missing > 0)
  std::uint64_t missing = 0;       // number of sequence numbers skipped before this one
  bool out_of_order = false;       // sequence <= last seen (duplicate or reordered)
};

struct WriterSequenceState {
  std::uint64_t first = 0;
  std::uint64_t last = 0;
  std::uint64_t received = 0;
  std::uint64_t gaps = 0;     // gap events
  std::uint64_t missing = 0;  // sequence numbers missing in total
  std::uint64_t out_of_order = 0;
};

class GapTracker {
 public:
  SequenceObservation observe(const std::string& writer_guid, std::uint64_t sequence);
  const std::unordered_map<std::string, WriterSequenceState>& writers() const { return writers_; }
  std::uint64_t totalMissing() const;
  std::uint64_t totalGaps() const;

 private:
  std::unordered_map<std::string, WriterSequenceState> writers_;
};

// "01.0f.3c.2a.10.00.00.00.01.00.00.00|0.0.1.3" style text of a 16-byte GUID (as Fast DDS prints).
std::string guidToString(const std::string& guid_bytes);

}  // namespace hexapod::telemetry
