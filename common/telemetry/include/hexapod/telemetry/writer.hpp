#pragma once
// SegmentWriter: appends framed records to segment files in one directory, rotates by size and
// by time, keeps an index (index.hxi), and flushes its buffer to the kernel at least every
// flush interval (a killed process loses at most that much; the file stays readable up to its
// last whole record). On a write error (disk full, directory not writable) the current file is
// cut back to its last whole record, the writer reports the error and stops writing until
// reopen() succeeds; the data already on disk stays intact.
// Not thread-safe: one thread (the recorder's writer thread) owns it.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "recording.pb.h"

namespace hexapod::telemetry {

// SegmentHeader.format_version written: 2 stores types as Fast DDS TypeObjects (1: IDL text).
inline constexpr std::uint32_t kFormatVersion = 2;

std::int64_t wallClockNs();
// A recording id from the wall clock: YYYYMMDDTHHMMSS-<pid>.
std::string makeRecordingId(std::int64_t wall_ns);

struct SegmentWriterOptions {
  std::string directory;
  std::string prefix = "rec";                      // file names: <prefix>-<id>-<NNNNN>.hxr
  std::uint64_t max_segment_bytes = 256ull << 20;  // rotate when a segment reaches this size
  double max_segment_seconds = 600.0;              // rotate when a segment is this old (<=0: never)
  double flush_interval_s = 0.2;        // buffer handed to the kernel at least this often
  std::size_t buffer_bytes = 1u << 20;  // or when the buffer reaches this size
  bool fsync_on_rotate = true;          // fdatasync a segment when it is closed
};

struct SegmentWriterStats {
  std::uint64_t records = 0;
  std::uint64_t samples = 0;
  std::uint64_t bytes = 0;
  std::uint32_t segments = 0;
  std::uint64_t failed_records = 0;  // records refused because of an error (write() false)
  std::uint64_t lost_samples =
      0;  // samples not on disk: refused, or in the buffer when writing failed
};

class SegmentWriter {
 public:
  // Creates the directory if needed and opens the first segment; on failure ok() is false and
  // lastError() says why (no exception: the recorder keeps running and retries).
  // now_ns: the clock the caller passes to write()/flush() (default: wall clock now).
  SegmentWriter(SegmentWriterOptions options, pb::SegmentHeader header_template,
                std::int64_t now_ns = wallClockNs());
  ~SegmentWriter();  // close()
  SegmentWriter(const SegmentWriter&) = delete;
  SegmentWriter& operator=(const SegmentWriter&) = delete;

  // Types and writers are remembered and repeated in every later segment header; a new type is
  // also written as a TypeDefinition record into the open segment.
  void addType(const pb::TypeDefinition& type, std::int64_t now_ns);
  void addWriter(const pb::WriterInfo& writer);

  // Appends one record (rotating first if the segment is full or old). False if not written.
  bool write(const pb::Record& record, std::int64_t now_ns);

  // Hands the buffer to the kernel if the flush interval has passed (or force).
  bool flush(std::int64_t now_ns, bool force = false);

  // Tries to open a fresh segment after an error. True when writing works again.
  bool reopen(std::int64_t now_ns);

  void close();

  bool ok() const { return fd_ >= 0 && error_.empty(); }
  const std::string& lastError() const { return error_; }
  // errno of the last error (ENOSPC: disk full), 0 when there is none or it had no errno.
  int lastErrno() const { return error_.empty() ? 0 : errno_; }
  const std::string& currentFile() const { return current_path_; }
  const SegmentWriterStats& stats() const { return stats_; }
  const std::string& recordingId() const { return recording_id_; }

 private:
  bool openSegment(std::int64_t now_ns);
  bool closeSegment(std::int64_t now_ns);
  bool writeOut();  // buffer -> fd
  void fail(const std::string& what, int err);
  void appendIndex(bool closed);

  SegmentWriterOptions opt_;
  pb::SegmentHeader header_template_;
  std::map<std::string, pb::TypeDefinition> types_;
  std::map<std::string, pb::WriterInfo> writers_;  // by guid bytes
  std::string recording_id_;
  std::string buffer_;
  std::string scratch_;
  int fd_ = -1;
  std::string current_path_;
  std::string previous_name_;
  std::string previous_kept_;        // previous_name_ before the segment being opened
  std::uint64_t file_bytes_ = 0;     // bytes in the file (written out)
  std::uint64_t segment_bytes_ = 0;  // bytes in the segment (written + buffered)
  std::uint64_t segment_records_ = 0;
  std::uint64_t buffered_samples_ = 0;  // samples in buffer_
  std::int64_t segment_opened_ns_ = 0;
  std::int64_t last_flush_ns_ = 0;
  std::int64_t first_sample_ns_ = 0;
  std::int64_t last_sample_ns_ = 0;
  std::map<std::string, std::pair<std::string, std::uint64_t>> topic_counts_;
  std::uint32_t next_index_ = 0;
  std::string error_;
  int errno_ = 0;
  SegmentWriterStats stats_;
};

}  // namespace hexapod::telemetry
