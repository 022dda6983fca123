// MCAP records, little endian as the spec has them; CRCs by zlib's crc32 (the spec's CRC-32).
#include "mcap_writer.hpp"

#include <zlib.h>

#include <algorithm>
#include <tuple>

namespace hexapod::log {

namespace {

enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

constexpr char kMagic[] = "\x89MCAP0\r\n";  // 8 bytes (without the terminator)

template <class T>
void le(std::string& b, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i)
    b += static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xFF);
}
void str(std::string& b, std::string_view s) {
  le<std::uint32_t>(b, static_cast<std::uint32_t>(s.size()));
  b.append(s);
}
std::string record(Op op, const std::string& content) {
  std::string r;
  r += static_cast<char>(op);
  le<std::uint64_t>(r, content.size());
  return r + content;
}
std::uint32_t crc(std::string_view s, std::uint32_t c = 0) {
  return static_cast<std::uint32_t>(
      ::crc32(c, reinterpret_cast<const Bytef*>(s.data()), static_cast<uInt>(s.size())));
}

}  // namespace

McapWriter::McapWriter(std::ostream& out, std::string_view library, std::size_t chunk_bytes)
    : out_(out), chunk_bytes_(chunk_bytes) {
  std::string h;
  str(h, "");  // profile: none (the messages are plain OMG CDR, not ROS)
  str(h, library);
  put(std::string(kMagic, 8) + record(kHeader, h));
}

void McapWriter::put(const std::string& bytes) {
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  data_crc_ = crc(bytes, data_crc_);
  offset_ += bytes.size();
}

std::uint16_t McapWriter::addSchema(std::string_view name, std::string_view encoding,
                                    std::string_view data) {
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  std::string c;
  le<std::uint16_t>(c, id);
  str(c, name);
  str(c, encoding);
  str(c, data);
  schema_records_.push_back(record(kSchema, c));
  put(schema_records_.back());
  return id;
}

std::uint16_t McapWriter::addChannel(std::uint16_t schema_id, std::string_view topic,
                                     std::string_view message_encoding,
                                     const std::map<std::string, std::string>& metadata) {
  const auto id = static_cast<std::uint16_t>(channel_records_.size() + 1);
  std::string c;
  le<std::uint16_t>(c, id);
  le<std::uint16_t>(c, schema_id);
  str(c, topic);
  str(c, message_encoding);
  std::string m;
  for (const auto& [k, v] : metadata) {
    str(m, k);
    str(m, v);
  }
  str(c, m);  // a map is its byte length, then its entries
  channel_records_.push_back(record(kChannel, c));
  put(channel_records_.back());
  channel_counts_[id];
  return id;
}

void McapWriter::addMessage(std::uint16_t channel_id, std::uint32_t sequence,
                            std::uint64_t log_time, std::uint64_t publish_time,
                            std::string_view data) {
  std::string c;
  le<std::uint16_t>(c, channel_id);
  le<std::uint32_t>(c, sequence);
  le<std::uint64_t>(c, log_time);
  le<std::uint64_t>(c, publish_time);
  c.append(data);
  if (chunk_.empty()) chunk_start_ = chunk_end_ = log_time;
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
  chunk_ += record(kMessage, c);
  first_time_ = message_count_ ? std::min(first_time_, log_time) : log_time;
  last_time_ = std::max(last_time_, log_time);
  ++message_count_;
  ++channel_counts_[channel_id];
  if (chunk_.size() >= chunk_bytes_) flushChunk();
}

void McapWriter::flushChunk() {
  if (chunk_.empty()) return;
  ChunkIndex ix{chunk_start_, chunk_end_, offset_, 0, 0, chunk_.size(), {}};
  std::string c;
  le<std::uint64_t>(c, chunk_start_);
  le<std::uint64_t>(c, chunk_end_);
  le<std::uint64_t>(c, chunk_.size());  // uncompressed size
  le<std::uint32_t>(c, crc(chunk_));
  str(c, "");  // compression: none
  le<std::uint64_t>(c, chunk_.size());
  c += chunk_;
  const std::string rec = record(kChunk, c);
  put(rec);
  ix.length = rec.size();
  const std::uint64_t index_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    std::string m;
    le<std::uint16_t>(m, channel);
    le<std::uint32_t>(m, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      le<std::uint64_t>(m, t);
      le<std::uint64_t>(m, off);
    }
    ix.index_offsets[channel] = offset_;
    put(record(kMessageIndex, m));
  }
  ix.index_length = offset_ - index_start;
  chunks_.push_back(std::move(ix));
  chunk_.clear();
  chunk_index_.clear();
}

bool McapWriter::finish() {
  if (finished_) return static_cast<bool>(out_);
  finished_ = true;
  flushChunk();
  std::string de;
  le<std::uint32_t>(de, data_crc_);  // CRC of everything before DataEnd, magic included
  put(record(kDataEnd, de));

  // Summary: groups of one opcode each, found through the Summary Offsets after them.
  const std::uint64_t summary_start = offset_;
  std::uint32_t summary_crc = 0;
  std::vector<std::tuple<Op, std::uint64_t, std::uint64_t>> groups;
  auto group = [&](Op op, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const std::uint64_t start = offset_;
    for (const auto& r : records) {
      put(r);
      summary_crc = crc(r, summary_crc);
    }
    groups.emplace_back(op, start, offset_ - start);
  };
  group(kSchema, schema_records_);
  group(kChannel, channel_records_);
  std::string st;
  le<std::uint64_t>(st, message_count_);
  le<std::uint16_t>(st, static_cast<std::uint16_t>(schema_records_.size()));
  le<std::uint32_t>(st, static_cast<std::uint32_t>(channel_records_.size()));
  le<std::uint32_t>(st, 0);  // attachments
  le<std::uint32_t>(st, 0);  // metadata
  le<std::uint32_t>(st, static_cast<std::uint32_t>(chunks_.size()));
  le<std::uint64_t>(st, first_time_);
  le<std::uint64_t>(st, last_time_);
  std::string counts;
  for (const auto& [channel, n] : channel_counts_) {
    le<std::uint16_t>(counts, channel);
    le<std::uint64_t>(counts, n);
  }
  le<std::uint32_t>(st, static_cast<std::uint32_t>(counts.size()));
  st += counts;
  group(kStatistics, {record(kStatistics, st)});
  std::vector<std::string> chunk_indexes;
  for (const auto& ix : chunks_) {
    std::string c;
    le<std::uint64_t>(c, ix.start_time);
    le<std::uint64_t>(c, ix.end_time);
    le<std::uint64_t>(c, ix.offset);
    le<std::uint64_t>(c, ix.length);
    std::string offsets;
    for (const auto& [channel, off] : ix.index_offsets) {
      le<std::uint16_t>(offsets, channel);
      le<std::uint64_t>(offsets, off);
    }
    le<std::uint32_t>(c, static_cast<std::uint32_t>(offsets.size()));
    c += offsets;
    le<std::uint64_t>(c, ix.index_length);
    str(c, "");
    le<std::uint64_t>(c, ix.records_size);  // compressed size (no compression)
    le<std::uint64_t>(c, ix.records_size);
    chunk_indexes.push_back(record(kChunkIndex, c));
  }
  group(kChunkIndex, chunk_indexes);

  const std::uint64_t summary_offset_start = offset_;
  for (const auto& [op, start, length] : groups) {
    std::string so;
    so += static_cast<char>(op);
    le<std::uint64_t>(so, start);
    le<std::uint64_t>(so, length);
    const std::string r = record(kSummaryOffset, so);
    put(r);
    summary_crc = crc(r, summary_crc);
  }
  // The footer's CRC covers the summary, the summary offsets and the footer up to this field.
  std::string f;
  le<std::uint64_t>(f, summary_start);
  le<std::uint64_t>(f, summary_offset_start);
  std::string footer = record(kFooter, f + "0000");
  footer.resize(footer.size() - 4);
  summary_crc = crc(footer, summary_crc);
  le<std::uint32_t>(footer, summary_crc);
  put(footer + std::string(kMagic, 8));
  out_.flush();
  return static_cast<bool>(out_);
}

}  // namespace hexapod::log
