#pragma once
// A recording on disk (one segment file or a directory of segments), read in order.
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "hexapod/telemetry/reader.hpp"
#include "hexapod/telemetry/type_decoder.hpp"
#include "recording.pb.h"

namespace hexapod::log {

namespace pb = telemetry::pb;

// Time range of an export/plot/replay: seconds relative to the first sample of the recording.
struct TimeRange {
  double from_s = 0.0, to_s = std::numeric_limits<double>::infinity();
};

// A path that is no recording: not a folder holding recorder segments (*.hxr), nor a segment.
class NotARecording : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Per topic: what `topics` lists and what a wrong --topic is compared with.
struct TopicSummary {
  std::string type;
  std::uint64_t samples = 0;
  std::int64_t first_ns = 0, last_ns = 0;  // reception times
};

class Recording {
 public:
  // Throws NotARecording, or telemetry::FileError when a file cannot be read.
  explicit Recording(const std::string& file_or_dir);

  const std::string& path() const { return path_; }
  const std::vector<std::string>& files() const { return files_; }
  std::uint64_t totalBytes() const { return total_bytes_; }

  // Every record of every segment in order. `fn(record, file index, offset)`; return false to
  // stop. progress(bytes_done) is called now and then. Read damage goes to issues().
  void forEach(const std::function<bool(const pb::Record&, std::size_t, std::uint64_t)>& fn,
               const std::function<void(std::uint64_t)>& progress = {});
  const std::vector<telemetry::ReadIssue>& issues() const { return issues_; }
  // The samples of the topics `keep` selects whose time t (s since the recording's first sample
  // of any topic) lies in `range`, in order: fn(sample, t); return false to stop. Reading stops
  // at the first sample past the range.
  void forEachSample(const TimeRange& range,
                     const std::function<bool(const std::string& topic)>& keep,
                     const std::function<bool(const pb::Sample&, double)>& fn,
                     const std::function<void(std::uint64_t)>& progress = {});

  // Every topic with samples (one pass over the recording).
  std::map<std::string, TopicSummary> topics();

  // Decoder for a type (nullptr if the recording holds no usable type objects for it; why()
  // says why, naming the file and byte offset of the record that holds the type).
  const telemetry::TypeDecoder* decoder(const std::string& type_name);
  std::string why(const std::string& type_name) const;
  // "<file>: offset <n>": the record forEach()/forEachSample() is delivering now.
  std::string where() const;

 private:
  void learnTypes(const pb::Record& r);
  std::string path_;
  std::vector<std::string> files_;
  std::uint64_t total_bytes_ = 0;
  std::vector<telemetry::ReadIssue> issues_;
  struct StoredType {
    pb::TypeDefinition definition;
    std::string where;         // file: offset of the record it came from
    std::uint32_t format = 0;  // format_version of the segment it came from
  };
  void learnType(const pb::TypeDefinition& t, std::uint32_t format);
  std::map<std::string, StoredType> types_;
  std::map<std::string, std::unique_ptr<telemetry::TypeDecoder>> decoders_;
  std::string at_file_;
  std::uint64_t at_offset_ = 0;
  std::uint32_t at_format_ = 0;
  std::map<std::string, std::string> decoder_errors_;
};

// Seconds since the epoch as "YYYY-MM-DD HH:MM:SS.mmm UTC".
std::string formatTime(std::int64_t ns);
// Selection of fields: empty = all; "a" matches "a", "a.b", "a[2]".
bool fieldSelected(const std::vector<std::string>& selection, const std::string& path);
std::vector<std::string> splitList(const std::string& s, char sep = ',');
// `candidates` sorted by edit distance to `wrong` (closest first; ties in their given order).
std::vector<std::string> closestFirst(const std::string& wrong,
                                      std::vector<std::string> candidates);
// "a, b, c" of the closest `max` candidates ("..., and 12 more" after them).
std::string closestList(const std::string& wrong, const std::vector<std::string>& candidates,
                        std::size_t max = 12);

}  // namespace hexapod::log
