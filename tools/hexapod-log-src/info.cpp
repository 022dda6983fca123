// hexapod-log info: what a recording holds, per segment and per topic.
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "commands.hpp"
#include "hexapod/telemetry/gaps.hpp"

namespace hexapod::log {

namespace {

struct TopicStats {
  std::string type;
  std::uint64_t samples = 0, bytes = 0, gap_events = 0, gap_missing_events = 0, lost = 0;
  std::int64_t first_ns = 0, last_ns = 0;
  std::set<std::string> writers;
  telemetry::GapTracker seq;
};

struct FileStats {
  std::uint64_t bytes = 0, records = 0, samples = 0;
  std::int64_t first_ns = 0, last_ns = 0;
  bool closed = false;
  std::uint64_t issues = 0;
};

double rateHz(std::uint64_t n, std::int64_t a, std::int64_t b) {
  return (n > 1 && b > a) ? (n - 1) / ((b - a) * 1e-9) : 0.0;
}

}  // namespace

int info(const Options& o) {
  Recording rec(o.path);
  std::map<std::string, TopicStats> topics;
  std::vector<FileStats> files(rec.files().size());
  std::uint64_t dropped = 0, lost = 0, errors = 0, incompatible = 0;
  std::vector<std::string> error_texts;
  std::vector<std::string> event_lines;
  rec.forEach([&](const pb::Record& r, std::size_t fi, std::uint64_t) {
    FileStats& f = files[fi];
    ++f.records;
    if (r.has_sample()) {
      const auto& s = r.sample();
      ++f.samples;
      if (!f.first_ns) f.first_ns = s.reception_ns();
      f.last_ns = s.reception_ns();
      TopicStats& t = topics[s.topic()];
      t.type = s.type_name();
      ++t.samples;
      t.bytes += s.payload().size();
      if (!t.first_ns) t.first_ns = s.reception_ns();
      t.last_ns = s.reception_ns();
      t.writers.insert(s.writer_guid());
      t.seq.observe(s.writer_guid(), s.sequence());
    } else if (r.has_event()) {
      const auto& e = r.event();
      switch (e.kind()) {
        case pb::Event::GAP:
          ++topics[e.topic()].gap_events;
          topics[e.topic()].gap_missing_events += e.count();
          break;
        case pb::Event::SAMPLE_LOST:
          topics[e.topic()].lost += e.count();
          lost += e.count();
          break;
        case pb::Event::DROPPED:
          dropped += e.count();
          break;
        case pb::Event::ERROR:
          ++errors;
          error_texts.push_back(formatTime(e.time_ns()) + " " + e.topic() + " " + e.message());
          break;
        case pb::Event::INCOMPATIBLE_QOS:
          ++incompatible;
          break;
        case pb::Event::SEGMENT_CLOSED:
          f.closed = true;
          break;
        default:
          break;
      }
      if (o.events && e.kind() != pb::Event::SEGMENT_CLOSED) {
        event_lines.push_back(
            fmt::format("{} {:<18} {:<28} {} first={} count={} {}", formatTime(e.time_ns()),
                        pb::Event::Kind_Name(e.kind()), e.topic(),
                        e.writer_guid().empty() ? "" : telemetry::guidToString(e.writer_guid()),
                        e.first_missing(), e.count(), e.message()));
      }
    }
    return true;
  });
  for (std::size_t i = 0; i < files.size(); ++i)
    files[i].bytes = std::filesystem::file_size(rec.files()[i]);
  std::uint64_t corrupt = 0, truncated = 0;
  for (const auto& is : rec.issues()) {
    (is.kind == telemetry::ReadIssue::Kind::TruncatedTail ? truncated : corrupt)++;
    for (std::size_t i = 0; i < files.size(); ++i) {
      if (rec.files()[i] == is.file) ++files[i].issues;
    }
  }
  std::uint64_t samples = 0, gaps = 0, missing = 0;
  std::int64_t first = 0, last = 0;
  for (auto& [name, t] : topics) {
    samples += t.samples;
    gaps += t.seq.totalGaps();
    missing += t.seq.totalMissing();
    if (t.samples && (!first || t.first_ns < first)) first = t.first_ns;
    if (t.last_ns > last) last = t.last_ns;
  }

  if (o.json) {
    using Json = nlohmann::ordered_json;
    Json j = {{"path", o.path},
              {"files", Json::array()},
              {"topics", Json::array()},
              {"issues", Json::array()}};
    for (std::size_t i = 0; i < files.size(); ++i) {
      const auto& f = files[i];
      j["files"].push_back({{"file", rec.files()[i]},
                            {"bytes", f.bytes},
                            {"records", f.records},
                            {"samples", f.samples},
                            {"first_ns", f.first_ns},
                            {"last_ns", f.last_ns},
                            {"closed", f.closed},
                            {"issues", f.issues}});
    }
    for (auto& [name, t] : topics) {
      if (!t.samples && !t.gap_events && !t.lost) continue;
      j["topics"].push_back(
          {{"topic", name},
           {"type", t.type},
           {"samples", t.samples},
           {"writers", t.writers.size()},
           {"first_ns", t.first_ns},
           {"last_ns", t.last_ns},
           {"rate_hz", std::round(rateHz(t.samples, t.first_ns, t.last_ns) * 1e3) / 1e3},
           {"gaps", t.seq.totalGaps()},
           {"missing", t.seq.totalMissing()},
           {"gap_events", t.gap_events},
           {"sample_lost", t.lost},
           {"decodable", rec.decoder(t.type) != nullptr}});
    }
    for (const auto& is : rec.issues()) {
      j["issues"].push_back(
          {{"file", is.file},
           {"offset", is.offset},
           {"kind",
            is.kind == telemetry::ReadIssue::Kind::TruncatedTail ? "truncated_tail" : "corrupt"},
           {"message", is.describe()}});
    }
    j.update(Json{{"samples", samples},
                  {"gaps", gaps},
                  {"missing", missing},
                  {"sample_lost", lost},
                  {"dropped", dropped},
                  {"errors", errors},
                  {"incompatible_qos", incompatible},
                  {"corrupt", corrupt},
                  {"truncated_tail", truncated},
                  {"first_ns", first},
                  {"last_ns", last}});
    fmt::print("{}\n", j.dump(-1, ' ', false, Json::error_handler_t::replace));
  } else {
    fmt::print("recording: {} ({} segment{}, {:.2f} MiB)\n", o.path.c_str(), files.size(),
               files.size() == 1 ? "" : "s", rec.totalBytes() / 1048576.0);
    if (samples) {
      fmt::print("time span: {} .. {} ({:.3f} s)\n", formatTime(first).c_str(),
                 formatTime(last).c_str(), (last - first) * 1e-9);
    }
    fmt::print("\n{:<44} {:>10} {:>9} {:>9} {:>9}  {}\n", "segment", "bytes", "records", "samples",
               "span s", "state");
    for (std::size_t i = 0; i < files.size(); ++i) {
      const auto& f = files[i];
      const std::string state =
          f.closed ? "closed" : "not closed (recorder running, killed, or write error)";
      fmt::print("{:<44} {:10} {:9} {:9} {:>9.3f}  {}{}\n",
                 std::filesystem::path(rec.files()[i]).filename().string().c_str(),
                 (unsigned long long)f.bytes, (unsigned long long)f.records,
                 (unsigned long long)f.samples, f.samples ? (f.last_ns - f.first_ns) * 1e-9 : 0.0,
                 state.c_str(),
                 f.issues ? (", " + std::to_string(f.issues) + " read issue(s)").c_str() : "");
    }
    fmt::print("\n{:<32} {:<34} {:>9} {:>4} {:>9} {:>8} {:>10} {:>6} {}\n", "topic", "type",
               "samples", "wrtr", "rate Hz", "gaps", "missing", "lost", "decode");
    for (auto& [name, t] : topics) {
      if (!t.samples && !t.gap_events && !t.lost) continue;
      fmt::print("{:<32} {:<34} {:9} {:4} {:>9.2f} {:8} {:10} {:6} {}\n", name.c_str(),
                 t.type.c_str(), (unsigned long long)t.samples, t.writers.size(),
                 rateHz(t.samples, t.first_ns, t.last_ns), (unsigned long long)t.seq.totalGaps(),
                 (unsigned long long)t.seq.totalMissing(), (unsigned long long)t.lost,
                 rec.decoder(t.type) ? "typeobj" : "raw only");
    }
    fmt::print(
        "\ntotal: {} samples; {} gaps ({} samples missing), {} DDS sample-lost, "
        "{} dropped by the recorder, {} errors, {} incompatible-QoS events\n",
        (unsigned long long)samples, (unsigned long long)gaps, (unsigned long long)missing,
        (unsigned long long)lost, (unsigned long long)dropped, (unsigned long long)errors,
        (unsigned long long)incompatible);
    for (const auto& e : error_texts) fmt::print("error: {}\n", e.c_str());
    for (const auto& l : event_lines) fmt::print("event: {}\n", l.c_str());
    if (!rec.issues().empty()) fmt::print("\n");
    for (const auto& is : rec.issues()) {
      fmt::print("{}: {}\n",
                 is.kind == telemetry::ReadIssue::Kind::TruncatedTail ? "truncated" : "CORRUPT",
                 is.describe().c_str());
    }
  }
  for (const auto& is : rec.issues()) {
    if (is.kind == telemetry::ReadIssue::Kind::Corrupt)
      fmt::print(stderr, "hexapod-log: {}\n", is.describe());
  }
  // Why a topic is raw only (a malformed stored type names its file and offset).
  std::set<std::string> told;
  for (const auto& [name, t] : topics) {
    if (t.samples && !rec.decoder(t.type) && told.insert(t.type).second) {
      fmt::print(stderr, "hexapod-log: {}\n", rec.why(t.type));
    }
  }
  return corrupt ? 3 : 0;
}

}  // namespace hexapod::log
