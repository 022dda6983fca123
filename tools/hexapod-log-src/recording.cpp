#include "recording.hpp"

#include <ctime>
#include <filesystem>

namespace hexapod::log {

Recording::Recording(const std::string& file_or_dir) : files_(telemetry::listSegments(file_or_dir)) {
  for (const auto& f : files_) total_bytes_ += std::filesystem::file_size(f);
  // Headers of every segment first: each repeats the types known when it was opened.
  for (const auto& f : files_) {
    try {
      telemetry::SegmentReader r(f);
      pb::Record rec;
      if (r.next(rec)) learnTypes(rec);
    } catch (const telemetry::FileError&) {
      // Reported again by forEach().
    }
  }
}

void Recording::learnTypes(const pb::Record& r) {
  if (r.has_header()) {
    for (const auto& t : r.header().types()) type_idl_.emplace(t.type_name(), t.idl_text());
  } else if (r.has_type()) {
    type_idl_.emplace(r.type().type_name(), r.type().idl_text());
  }
}

void Recording::forEachSample(const TimeRange& range, const std::function<bool(const std::string&)>& keep,
                              const std::function<bool(const pb::Sample&, double)>& fn,
                              const std::function<void(std::uint64_t)>& progress) {
  std::int64_t t0 = 0;
  forEach(
      [&](const pb::Record& r, std::size_t, std::uint64_t) {
        if (!r.has_sample()) return true;
        const auto& s = r.sample();
        if (!t0) t0 = s.reception_ns();
        if (!keep(s.topic())) return true;
        const double t = static_cast<double>(s.reception_ns() - t0) * 1e-9;
        if (t < range.from_s) return true;
        if (t > range.to_s) return false;
        return fn(s, t);
      },
      progress);
}

void Recording::forEach(const std::function<bool(const pb::Record&, std::size_t, std::uint64_t)>& fn,
                        const std::function<void(std::uint64_t)>& progress) {
  issues_.clear();
  std::uint64_t done = 0;
  pb::Record rec;
  for (std::size_t i = 0; i < files_.size(); ++i) {
    std::unique_ptr<telemetry::SegmentReader> r;
    try {
      r = std::make_unique<telemetry::SegmentReader>(files_[i]);
    } catch (const telemetry::FileError& e) {
      telemetry::ReadIssue is;
      is.file = files_[i];
      is.message = e.what();
      issues_.push_back(is);
      continue;
    }
    std::uint64_t offset = 0, n = 0;
    bool stop = false;
    while (r->next(rec, &offset)) {
      if (rec.has_header() || rec.has_type()) learnTypes(rec);
      if (!fn(rec, i, offset)) {
        stop = true;
        break;
      }
      if (progress && (++n & 0x3FFF) == 0) progress(done + r->frames().position());
    }
    done += r->frames().size();
    issues_.insert(issues_.end(), r->issues().begin(), r->issues().end());
    if (progress) progress(done);
    if (stop) break;
  }
}

const telemetry::CdrDecoder* Recording::decoder(const std::string& type_name) {
  auto it = decoders_.find(type_name);
  if (it != decoders_.end()) return it->second.get();
  auto idl = type_idl_.find(type_name);
  std::unique_ptr<telemetry::CdrDecoder> d;
  if (idl == type_idl_.end()) {
    decoder_errors_[type_name] = "no IDL for type " + type_name + " in the recording";
  } else {
    try {
      d = telemetry::makeDecoder(type_name, idl->second);
    } catch (const std::exception& e) {
      decoder_errors_[type_name] = e.what();
    }
  }
  return (decoders_[type_name] = std::move(d)).get();
}

std::string Recording::why(const std::string& type_name) const {
  auto it = decoder_errors_.find(type_name);
  return it == decoder_errors_.end() ? std::string() : it->second;
}

std::string formatTime(std::int64_t ns) {
  const std::time_t t = static_cast<std::time_t>(ns / 1000000000);
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char b[64];
  std::snprintf(b, sizeof b, "%04d-%02d-%02d %02d:%02d:%02d.%03d UTC", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>((ns / 1000000) % 1000));
  return b;
}

bool fieldSelected(const std::vector<std::string>& sel, const std::string& path) {
  if (sel.empty()) return true;
  for (const auto& f : sel) {
    if (path.size() < f.size() || path.compare(0, f.size(), f) != 0) continue;
    if (path.size() == f.size() || path[f.size()] == '.' || path[f.size()] == '[') return true;
  }
  return false;
}

std::vector<std::string> splitList(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else if (c != ' ') {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

}  // namespace hexapod::log
