#pragma once
// Reading recorded files (segments or the index). The file is memory-mapped; records are read in
// order up to the last whole record. A damaged record (bad magic, impossible length, CRC or
// Protobuf error) is reported with file name and byte offset, and reading resumes at the next
// frame magic that starts a valid record. A record cut off at the end of the file (crash while
// writing) is reported as a truncated tail.
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "recording.pb.h"

namespace hexapod::telemetry {

struct ReadIssue {
  enum class Kind { Corrupt, TruncatedTail };
  Kind kind = Kind::Corrupt;
  std::string file;
  std::uint64_t offset = 0;         // byte offset of the damaged frame
  std::uint64_t skipped_bytes = 0;  // bytes skipped until the next good record (or end of file)
  std::string message;

  // "<file>: offset <n>: <message> (skipped <k> bytes)"
  std::string describe() const;
};

class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Raw frames of one file.
class FrameReader {
 public:
  explicit FrameReader(const std::string& path);  // throws FileError
  ~FrameReader();
  FrameReader(const FrameReader&) = delete;
  FrameReader& operator=(const FrameReader&) = delete;

  // Next intact payload; false at end of file. Damage is appended to issues().
  bool next(std::string_view& payload, std::uint64_t& offset);

  // Lets the caller reject a payload whose CRC matched (e.g. it does not parse): the reader
  // records an issue at `offset` and resynchronises after it.
  void reject(std::uint64_t offset, const std::string& message);

  const std::string& path() const { return path_; }
  std::uint64_t size() const { return size_; }
  std::uint64_t position() const { return pos_; }
  const std::vector<ReadIssue>& issues() const { return issues_; }

 private:
  bool frameAt(std::uint64_t pos, std::string_view& payload, std::string& why,
               bool& truncated) const;
  std::uint64_t resync(std::uint64_t from) const;  // next offset whose frame is valid, or size_

  std::string path_;
  const unsigned char* data_ = nullptr;
  std::uint64_t size_ = 0;
  std::uint64_t pos_ = 0;
  std::vector<ReadIssue> issues_;
};

// Records of a segment file.
class SegmentReader {
 public:
  explicit SegmentReader(const std::string& path) : frames_(path) {}
  bool next(pb::Record& record, std::uint64_t* offset = nullptr);
  const FrameReader& frames() const { return frames_; }
  const std::vector<ReadIssue>& issues() const { return frames_.issues(); }

 private:
  FrameReader frames_;
};

// Segment files (*.hxr) of a directory in name order, or the one file given.
std::vector<std::string> listSegments(const std::string& file_or_dir);

}  // namespace hexapod::telemetry
