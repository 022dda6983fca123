#pragma once
// A writer of MCAP files (https://mcap.dev/spec, format version 0): magic, Header, Schema and
// Channel records in the data section, Messages in uncompressed Chunks each followed by its
// Message Index records, then DataEnd with the data section's CRC, a Summary (Schemas,
// Channels, Statistics, Chunk Indexes), its Summary Offsets, Footer and magic. Indexed readers
// can seek by time and channel; streaming readers read it front to back. No DDS here.
#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace hexapod::log {

class McapWriter {
 public:
  // Writes the magic and the Header record. `out` must be binary and stay open until finish().
  McapWriter(std::ostream& out, std::string_view library,
             std::size_t chunk_bytes = std::size_t{4} << 20);

  // Ids start at 1 (schema id 0 means "no schema" to a Channel).
  std::uint16_t addSchema(std::string_view name, std::string_view encoding, std::string_view data);
  std::uint16_t addChannel(std::uint16_t schema_id, std::string_view topic,
                           std::string_view message_encoding,
                           const std::map<std::string, std::string>& metadata = {});
  // Times in ns since the epoch.
  void addMessage(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                  std::uint64_t publish_time, std::string_view data);
  // Writes the last chunk, DataEnd, the summary and the footer. False if the stream failed.
  bool finish();

  std::uint64_t messages() const { return message_count_; }

 private:
  struct ChunkIndex {
    std::uint64_t start_time, end_time, offset, length, index_length, records_size;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  void put(const std::string& bytes);  // to the stream; CRC and offset kept
  void flushChunk();

  std::ostream& out_;
  std::size_t chunk_bytes_;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;
  std::vector<std::string> schema_records_, channel_records_;  // repeated in the summary
  // The open chunk: its records, per-channel (log_time, offset) lists, time span.
  std::string chunk_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::vector<ChunkIndex> chunks_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t message_count_ = 0, first_time_ = 0, last_time_ = 0;
  bool finished_ = false;
};

}  // namespace hexapod::log
