// Recording file format: framing, round trip, crash truncation, corruption with resync, rotation.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "hexapod/telemetry/framing.hpp"
#include "hexapod/telemetry/reader.hpp"
#include "hexapod/telemetry/writer.hpp"
#include "temp_dir.hpp"

using namespace hexapod::telemetry;
namespace fs = std::filesystem;

namespace {

pb::Record sampleRecord(std::uint64_t seq) {
  pb::Record r;
  auto* s = r.mutable_sample();
  s->set_topic("SensorLengths");
  s->set_type_name("hexapod::msg::SensorLengths");
  s->set_writer_guid(std::string(16, '\x01'));
  s->set_sequence(seq);
  s->set_source_ns(1'000'000'000LL + static_cast<std::int64_t>(seq) * 1'000'000);
  s->set_reception_ns(s->source_ns() + 50'000);
  s->set_payload(std::string("\x00\x01\x00\x00", 4) +
                 std::string(40, static_cast<char>(seq & 0xFF)));
  return r;
}

SegmentWriterOptions options(const fs::path& dir) {
  SegmentWriterOptions o;
  o.directory = dir.string();
  o.flush_interval_s = 0.0;
  return o;
}

struct ReadBack {
  std::vector<std::uint64_t> sequences;
  std::vector<ReadIssue> issues;
  int headers = 0;
};

ReadBack readAll(const std::string& file_or_dir) {
  ReadBack rb;
  for (const auto& f : listSegments(file_or_dir)) {
    SegmentReader r(f);
    pb::Record rec;
    while (r.next(rec)) {
      if (rec.has_sample()) rb.sequences.push_back(rec.sample().sequence());
      if (rec.has_header()) ++rb.headers;
    }
    rb.issues.insert(rb.issues.end(), r.issues().begin(), r.issues().end());
  }
  return rb;
}

std::string onlySegment(const fs::path& dir) {
  const auto segs = listSegments(dir.string());
  REQUIRE(segs.size() == 1);
  return segs.front();
}

}  // namespace

TEST_CASE("crc32 matches the standard check value", "[telemetry]") {
  const char* s = "123456789";
  CHECK(crc32(s, 9) == 0xCBF43926u);
  CHECK(crc32(s + 4, 5, crc32(s, 4)) == 0xCBF43926u);
}

TEST_CASE("records round trip through a segment", "[telemetry]") {
  TempDir dir("roundtrip");
  pb::SegmentHeader h;
  h.set_domain_id(151);
  {
    SegmentWriter w(options(dir.path), h, 0);
    REQUIRE(w.ok());
    pb::TypeDefinition t;
    t.set_type_name("hexapod::msg::SensorLengths");
    t.add_type_objects()->set_object(
        "module hexapod { module msg { struct SensorLengths { double l[6]; }; }; };");  // opaque
                                                                                        // bytes
                                                                                        // here
    w.addType(t, 0);
    for (std::uint64_t i = 1; i <= 1000; ++i) REQUIRE(w.write(sampleRecord(i), 0));
    CHECK(w.stats().samples == 1000);
  }
  const std::string seg = onlySegment(dir.path);
  SegmentReader r(seg);
  pb::Record rec;
  REQUIRE(r.next(rec));
  REQUIRE(rec.has_header());
  CHECK(rec.header().domain_id() == 151);
  CHECK(rec.header().format_version() == kFormatVersion);
  REQUIRE(r.next(rec));
  REQUIRE(rec.has_type());
  CHECK(rec.type().type_name() == "hexapod::msg::SensorLengths");
  std::uint64_t n = 0;
  bool closed = false;
  while (r.next(rec)) {
    if (rec.has_sample()) {
      ++n;
      const auto expect = sampleRecord(n);
      CHECK(rec.sample().SerializeAsString() == expect.sample().SerializeAsString());
    }
    if (rec.has_event() && rec.event().kind() == pb::Event::SEGMENT_CLOSED) closed = true;
  }
  CHECK(n == 1000);
  CHECK(closed);
  CHECK(r.issues().empty());
  CHECK(fs::exists(dir.path / "index.hxi"));
}

TEST_CASE("a truncated file reads up to its last whole record", "[telemetry]") {
  TempDir dir("truncated");
  {
    SegmentWriter w(options(dir.path), {}, 0);
    for (std::uint64_t i = 1; i <= 100; ++i) w.write(sampleRecord(i), 0);
  }
  const std::string seg = onlySegment(dir.path);
  const auto full = fs::file_size(seg);
  // Cut inside the last sample (the closing event is ~20 bytes, a sample ~100).
  fs::resize_file(seg, full - 60);
  const ReadBack rb = readAll(seg);
  REQUIRE(rb.sequences.size() == 99);
  CHECK(rb.sequences.back() == 99);
  REQUIRE(rb.issues.size() == 1);
  CHECK(rb.issues[0].kind == ReadIssue::Kind::TruncatedTail);
  CHECK(rb.issues[0].file == seg);
  CHECK(rb.issues[0].describe().find(seg) == 0);
  CHECK(rb.issues[0].describe().find("truncated") != std::string::npos);
}

TEST_CASE("a corrupted byte in the middle names file and offset, later records are read",
          "[telemetry]") {
  TempDir dir("corrupt");
  {
    SegmentWriter w(options(dir.path), {}, 0);
    for (std::uint64_t i = 1; i <= 200; ++i) w.write(sampleRecord(i), 0);
  }
  const std::string seg = onlySegment(dir.path);
  // Find where sample 100 starts, then flip a byte inside its payload.
  std::uint64_t offset100 = 0;
  {
    SegmentReader r(seg);
    pb::Record rec;
    std::uint64_t off = 0;
    while (r.next(rec, &off)) {
      if (rec.has_sample() && rec.sample().sequence() == 100) offset100 = off;
    }
  }
  REQUIRE(offset100 > 0);
  {
    std::fstream f(seg, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(offset100 + kFrameHeaderSize + 30));
    f.put('\x5A');
  }
  const ReadBack rb = readAll(seg);
  CHECK(rb.sequences.size() == 199);
  CHECK(std::find(rb.sequences.begin(), rb.sequences.end(), 100) == rb.sequences.end());
  CHECK(rb.sequences.back() == 200);
  REQUIRE(rb.issues.size() == 1);
  CHECK(rb.issues[0].kind == ReadIssue::Kind::Corrupt);
  CHECK(rb.issues[0].offset == offset100);
  const std::string text = rb.issues[0].describe();
  CHECK(text.find(seg + ": offset " + std::to_string(offset100)) == 0);
  CHECK(text.find("CRC") != std::string::npos);

  SECTION("a damaged length field too") {
    std::fstream f(seg, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(offset100 + 5));
    f.put('\x7F');
    f.close();
    const ReadBack rb2 = readAll(seg);
    CHECK(rb2.sequences.size() == 199);
    CHECK(rb2.sequences.back() == 200);
    REQUIRE(rb2.issues.size() == 1);
    CHECK(rb2.issues[0].offset == offset100);
  }
}

TEST_CASE("segments rotate by size and by time; headers repeat types", "[telemetry]") {
  TempDir dir("rotate");
  SegmentWriterOptions o = options(dir.path);
  SECTION("by size") {
    o.max_segment_bytes = 10'000;
    {
      SegmentWriter w(o, {}, 0);
      pb::TypeDefinition t;
      t.set_type_name("T");
      t.add_type_objects()->set_object("struct T { long a; };");  // opaque bytes here
      w.addType(t, 0);
      for (std::uint64_t i = 1; i <= 1000; ++i) REQUIRE(w.write(sampleRecord(i), 0));
      CHECK(w.stats().segments > 5);
    }
    const auto segs = listSegments(dir.path.string());
    CHECK(segs.size() > 5);
    for (std::size_t k = 0; k < segs.size(); ++k) {
      CHECK(fs::file_size(segs[k]) < 10'000 + 200);
      SegmentReader r(segs[k]);
      pb::Record rec;
      REQUIRE(r.next(rec));
      REQUIRE(rec.has_header());
      CHECK(rec.header().segment_index() == k);
      if (k == 0) {  // learnt after the first header: written as a record
        REQUIRE(r.next(rec));
        REQUIRE(rec.has_type());
        CHECK(rec.type().type_name() == "T");
      } else {  // repeated in every later header
        REQUIRE(rec.header().types_size() == 1);
        CHECK(rec.header().types(0).type_name() == "T");
      }
    }
    const ReadBack rb = readAll(dir.path.string());
    REQUIRE(rb.sequences.size() == 1000);
    for (std::size_t i = 0; i < rb.sequences.size(); ++i) CHECK(rb.sequences[i] == i + 1);
    CHECK(rb.issues.empty());
    // The index lists every segment opened and closed.
    FrameReader idx((dir.path / "index.hxi").string());
    std::string_view payload;
    std::uint64_t off = 0;
    int closed = 0;
    std::uint64_t indexed_samples = 0;
    while (idx.next(payload, off)) {
      pb::IndexEntry e;
      REQUIRE(e.ParseFromArray(payload.data(), static_cast<int>(payload.size())));
      if (e.closed()) {
        ++closed;
        for (const auto& t : e.topics()) indexed_samples += t.samples();
      }
    }
    CHECK(closed == static_cast<int>(segs.size()));
    CHECK(indexed_samples == 1000);
  }
  SECTION("by time") {
    o.max_segment_seconds = 1.0;
    {
      SegmentWriter w(o, {}, 0);
      for (std::uint64_t i = 1; i <= 100; ++i) {
        // Simulated clock: 50 ms per sample -> a new segment every ~20 samples.
        REQUIRE(w.write(sampleRecord(i), static_cast<std::int64_t>(i) * 50'000'000));
      }
    }
    CHECK(listSegments(dir.path.string()).size() >= 5);
    CHECK(readAll(dir.path.string()).sequences.size() == 100);
  }
}

TEST_CASE("an unwritable directory is a clear error, not an exception", "[telemetry]") {
  TempDir dir("unwritable");
  const fs::path file = dir.path / "plain-file";
  std::ofstream(file) << "x";
  SegmentWriterOptions o = options(file / "sub");
  SegmentWriter w(o, {}, 0);
  CHECK_FALSE(w.ok());
  CHECK(w.lastError().find("plain-file") != std::string::npos);
  CHECK_FALSE(w.write(sampleRecord(1), 0));
  CHECK(w.stats().failed_records == 1);
}

TEST_CASE("buffered records reach the file at the flush interval", "[telemetry]") {
  TempDir dir("flush");
  SegmentWriterOptions o = options(dir.path);
  o.flush_interval_s = 0.5;
  SegmentWriter w(o, {}, 0);
  const std::string seg = w.currentFile();
  const auto header_only = fs::file_size(seg);
  REQUIRE(w.write(sampleRecord(1), 100'000'000));  // 0.1 s: still buffered
  CHECK(fs::file_size(seg) == header_only);
  REQUIRE(w.write(sampleRecord(2), 600'000'000));  // 0.6 s: flushed
  CHECK(fs::file_size(seg) > header_only);
  CHECK(readAll(seg).sequences.size() == 2);
}
