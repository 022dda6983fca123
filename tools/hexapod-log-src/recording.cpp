#include "recording.hpp"

#include <fmt/format.h>

#include "hexapod/cli/suggest.hpp"
#include "hexapod/telemetry/framing.hpp"
#include "hexapod/telemetry/writer.hpp"

#include <algorithm>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>

namespace hexapod::log {

namespace {

std::vector<std::string> segmentsOf(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw NotARecording(path + ": no such file or folder");
  const bool dir = fs::is_directory(path, ec);
  std::vector<std::string> files = telemetry::listSegments(path);
  if (dir && files.empty())
    throw NotARecording(path + ": not a recording (no recorder segments *.hxr in this folder)");
  if (!dir && fs::path(path).extension() != ".hxr") {
    // A single file must be a segment: named *.hxr (a damaged one is still read, its damage
    // reported), or starting with the frame magic.
    char magic[sizeof telemetry::kFrameMagic] = {};
    std::ifstream in(path, std::ios::binary);
    if (!in.read(magic, sizeof magic) ||
        std::memcmp(magic, telemetry::kFrameMagic, sizeof magic) != 0) {
      throw NotARecording(path +
                          ": not a recording (neither a folder of recorder segments *.hxr nor "
                          "a segment)");
    }
  }
  return files;
}

}  // namespace

Recording::Recording(const std::string& file_or_dir)
    : path_(file_or_dir), files_(segmentsOf(file_or_dir)) {
  for (const auto& f : files_) total_bytes_ += std::filesystem::file_size(f);
  // Headers of every segment first: each repeats the types known when it was opened.
  for (const auto& f : files_) {
    try {
      telemetry::SegmentReader r(f);
      pb::Record rec;
      at_file_ = f;
      at_offset_ = 0;
      if (r.next(rec, &at_offset_)) learnTypes(rec);
    } catch (const telemetry::FileError&) {
      // Reported again by forEach().
    }
  }
}

void Recording::learnTypes(const pb::Record& r) {
  if (r.has_header()) {
    at_format_ = r.header().format_version();
    for (const auto& t : r.header().types()) learnType(t, at_format_);
  } else if (r.has_type()) {
    learnType(r.type(), at_format_);
  }
}

void Recording::learnType(const pb::TypeDefinition& t, std::uint32_t format) {
  // The first definition seen is kept: every later one of a recording repeats it.
  auto [it, fresh] = types_.try_emplace(t.type_name());
  if (!fresh && it->second.definition.type_objects_size() > 0) return;
  it->second.definition = t;
  it->second.where = where();
  it->second.format = format;
}

std::string Recording::where() const { return fmt::format("{}: offset {}", at_file_, at_offset_); }

void Recording::forEachSample(const TimeRange& range,
                              const std::function<bool(const std::string&)>& keep,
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

void Recording::forEach(
    const std::function<bool(const pb::Record&, std::size_t, std::uint64_t)>& fn,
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
    std::uint64_t n = 0;
    bool stop = false;
    at_file_ = files_[i];
    while (r->next(rec, &at_offset_)) {
      if (rec.has_header() || rec.has_type()) learnTypes(rec);
      if (!fn(rec, i, at_offset_)) {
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

std::map<std::string, TopicSummary> Recording::topics() {
  std::map<std::string, TopicSummary> out;
  forEach([&](const pb::Record& r, std::size_t, std::uint64_t) {
    if (!r.has_sample()) return true;
    const auto& s = r.sample();
    TopicSummary& t = out[s.topic()];
    t.type = s.type_name();
    if (!t.samples++) t.first_ns = s.reception_ns();
    t.last_ns = s.reception_ns();
    return true;
  });
  return out;
}

const telemetry::TypeDecoder* Recording::decoder(const std::string& type_name) {
  auto it = decoders_.find(type_name);
  if (it != decoders_.end()) return it->second.get();
  auto t = types_.find(type_name);
  std::unique_ptr<telemetry::TypeDecoder> d;
  if (t == types_.end()) {
    decoder_errors_[type_name] = "no type definition for " + type_name + " in the recording";
  } else if (t->second.definition.type_objects_size() == 0 &&
             t->second.format < telemetry::kFormatVersion) {
    decoder_errors_[type_name] = fmt::format(
        "{}: type {} is stored as IDL text (recording format {}); this hexapod-log decodes the "
        "TypeObjects of format {} only",
        t->second.where, type_name, t->second.format, telemetry::kFormatVersion);
  } else {
    try {
      d = telemetry::TypeDecoder::load(t->second.definition);
    } catch (const std::exception& e) {
      decoder_errors_[type_name] = t->second.where + ": " + e.what();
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
  return fmt::format("{:04d}-{:02d}-{:02d} {:02d}:{:02d}:{:02d}.{:03d} UTC", tm.tm_year + 1900,
                     tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                     static_cast<int>((ns / 1000000) % 1000));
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

namespace hexapod::log {

std::vector<std::string> closestFirst(const std::string& wrong,
                                      std::vector<std::string> candidates) {
  std::vector<std::pair<std::size_t, std::string>> scored;
  scored.reserve(candidates.size());
  for (auto& c : candidates) scored.emplace_back(cli::editDistance(wrong, c), std::move(c));
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<std::string> out;
  out.reserve(scored.size());
  for (auto& [d, c] : scored) out.push_back(std::move(c));
  return out;
}

std::string closestList(const std::string& wrong, const std::vector<std::string>& candidates,
                        std::size_t max) {
  const auto sorted = closestFirst(wrong, candidates);
  std::string out;
  for (std::size_t i = 0; i < sorted.size() && i < max; ++i) out += (i ? ", " : "") + sorted[i];
  if (sorted.size() > max) out += fmt::format(", and {} more", sorted.size() - max);
  return out.empty() ? "(none)" : out;
}

}  // namespace hexapod::log
