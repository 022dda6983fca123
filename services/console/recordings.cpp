#include "recordings.hpp"

#include "recording.hpp"  // tools/hexapod-log-src (library hexapod_log_recording)

#include <cmath>
#include <filesystem>
#include <vector>

namespace hexapod::console {

namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

/// `file` under `dir` (a recorder segment or a folder of them), refused when it leaves `dir`.
std::string pathUnder(const std::string& dir, const std::string& file) {
  if (dir.empty()) throw RecordingRequestError("this console has no recordings_dir");
  if (file.empty()) throw RecordingRequestError("no file given");
  const fs::path rel(file);
  if (rel.is_absolute() || file.find("..") != std::string::npos)
    throw RecordingRequestError("file '" + file + "' is not a name under the recordings folder");
  const fs::path p = fs::path(dir) / rel;
  std::error_code ec;
  if (!fs::exists(p, ec)) throw RecordingRequestError("no recording '" + file + "'");
  return p.string();
}

log::Recording open(const std::string& dir, const std::string& file) {
  try {
    return log::Recording(pathUnder(dir, file));
  } catch (const log::NotARecording& e) {
    throw RecordingRequestError(e.what());
  }
}

}  // namespace

Json listRecordings(const std::string& dir) {
  Json files = Json::array();
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    const auto rel = fs::relative(it->path(), dir, ec).string();
    files.push_back(Json{{"name", rel}, {"size_bytes", it->file_size(ec)}});
    if (files.size() >= 1000) break;
  }
  return Json{{"dir", dir}, {"files", std::move(files)}};
}

Json recordingTopics(const std::string& dir, const std::string& file) {
  auto rec = open(dir, file);
  Json topics = Json::array();
  for (const auto& [name, t] : rec.topics())
    topics.push_back(Json{{"name", name}, {"type", t.type}, {"samples", t.samples}});
  return Json{{"file", file}, {"topics", std::move(topics)}};
}

Json recordingFields(const std::string& dir, const std::string& file, const std::string& topic) {
  auto rec = open(dir, file);
  Json fields = Json::array();
  std::string type;
  bool found = false;
  std::vector<telemetry::FieldValue> values;
  rec.forEachSample(
      log::TimeRange{}, [&](const std::string& t) { return t == topic; },
      [&](const log::pb::Sample& s, double) {
        found = true;
        type = s.type_name();
        const auto* dec = rec.decoder(type);
        if (!dec) throw RecordingRequestError(topic + ": " + rec.why(type));
        dec->decode(reinterpret_cast<const std::uint8_t*>(s.payload().data()), s.payload().size(),
                    values);
        for (const auto& v : values)
          if (v.value.isNumeric())
            fields.push_back(Json{{"path", v.path}, {"unit", v.unit ? *v.unit : ""}});
        return false;  // the first sample names the fields
      });
  if (!found) throw RecordingRequestError("no sample of topic '" + topic + "' in " + file);
  return Json{{"file", file}, {"topic", topic}, {"type", type}, {"fields", std::move(fields)}};
}

Json recordingSeries(const std::string& dir, const std::string& file, const std::string& topic,
                     const std::string& field, std::size_t max_points) {
  auto rec = open(dir, file);
  std::vector<double> t_s, v;
  std::string unit;
  bool have_field = false, found = false;
  const telemetry::TypeDecoder* dec = nullptr;
  std::vector<telemetry::FieldValue> values;
  rec.forEachSample(
      log::TimeRange{}, [&](const std::string& t) { return t == topic; },
      [&](const log::pb::Sample& s, double t) {
        if (!found) {
          found = true;
          dec = rec.decoder(s.type_name());
          if (!dec) throw RecordingRequestError(topic + ": " + rec.why(s.type_name()));
        }
        try {
          dec->decode(reinterpret_cast<const std::uint8_t*>(s.payload().data()), s.payload().size(),
                      values);
        } catch (const std::exception&) {
          return true;  // a sample that does not decode is left out
        }
        for (const auto& fv : values) {
          if (fv.path != field || !fv.value.isNumeric()) continue;
          have_field = true;
          if (unit.empty() && fv.unit) unit = *fv.unit;
          t_s.push_back(t);
          v.push_back(fv.value.asDouble());
          break;
        }
        return true;
      });
  if (!found) throw RecordingRequestError("no sample of topic '" + topic + "' in " + file);
  if (!have_field)
    throw RecordingRequestError("topic '" + topic + "' has no numeric field '" + field + "'");
  const std::size_t n = t_s.size();
  const std::size_t stride =
      max_points == 0 ? 1 : std::max<std::size_t>(1, (n + max_points - 1) / max_points);
  Json jt = Json::array(), jv = Json::array();
  for (std::size_t i = 0; i < n; i += stride) {
    jt.push_back(t_s[i]);
    jv.push_back(std::isfinite(v[i]) ? Json(v[i]) : Json(nullptr));
  }
  return Json{{"file", file}, {"topic", topic},  {"field", field},       {"unit", unit},
              {"samples", n}, {"every", stride}, {"t_s", std::move(jt)}, {"v", std::move(jv)}};
}

}  // namespace hexapod::console
