#pragma once
// The page's recording browser: the recorder's files under the console's recordings_dir, a
// file's topics, a topic's numeric fields and one field against time, read with hexapod-log's
// reader (tools/hexapod-log-src/recording.hpp: the same decoding as `hexapod-log plot`).
// Called from the server's worker thread, never the I/O thread: a long recording takes seconds.
#include <nlohmann/json.hpp>

#include <cstddef>
#include <stdexcept>
#include <string>

namespace hexapod::console {

/// A request the recording browser cannot answer (no such file, topic or field): 400 with it.
class RecordingRequestError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// {"dir", "files": [{"name", "size_bytes"}]} (at most 1000 files; names relative to `dir`).
nlohmann::json listRecordings(const std::string& dir);
/// {"file", "topics": [{"name", "type", "samples"}]}.
nlohmann::json recordingTopics(const std::string& dir, const std::string& file);
/// {"file", "topic", "type", "fields": [{"path", "unit"}]}: the numeric fields of its first sample.
nlohmann::json recordingFields(const std::string& dir, const std::string& file,
                               const std::string& topic);
/// {"file", "topic", "field", "unit", "samples", "t_s": [...], "v": [...]}: the field's values
/// against the time since the recording's first sample, every n-th sample so that at most
/// `max_points` are sent (samples says how many there were).
nlohmann::json recordingSeries(const std::string& dir, const std::string& file,
                               const std::string& topic, const std::string& field,
                               std::size_t max_points);

}  // namespace hexapod::console
