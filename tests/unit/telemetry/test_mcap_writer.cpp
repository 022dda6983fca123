// The MCAP writer's layout, walked record by record (the reader the integration test uses,
// @mcap/core, is the independent check; this one pins the offsets and CRCs): magic at both
// ends, every record framed, chunks holding the messages with indexes pointing at them, the
// footer pointing at the summary and its offsets, the CRCs zlib computes.
#include <zlib.h>
#include <catch2/catch.hpp>

#include <cstring>
#include <map>
#include <sstream>

#include "mcap_writer.hpp"

using hexapod::log::McapWriter;

namespace {

std::uint64_t u(const std::string& b, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = v << 8 | static_cast<unsigned char>(b.at(at + i));
  return v;
}

std::uint32_t crcOf(const std::string& b, std::size_t from, std::size_t to) {
  return static_cast<std::uint32_t>(
      ::crc32(0, reinterpret_cast<const Bytef*>(b.data() + from), static_cast<uInt>(to - from)));
}

struct Rec {
  int op;
  std::size_t at, content, length;  // record start, content start, content length
};

std::vector<Rec> records(const std::string& b, std::size_t from, std::size_t to) {
  std::vector<Rec> out;
  for (std::size_t p = from; p < to;) {
    const std::size_t len = u(b, p + 1, 8);
    out.push_back({static_cast<unsigned char>(b[p]), p, p + 9, len});
    p += 9 + len;
    REQUIRE(p <= to);
  }
  return out;
}

}  // namespace

TEST_CASE("MCAP files are framed, chunked, indexed and summarised", "[telemetry][mcap]") {
  std::ostringstream os;
  McapWriter w(os, "test", 200);  // small chunks: several of them
  const auto s = w.addSchema("a::B", "omgidl", "module a { struct B { long x; }; };\n");
  const auto c1 = w.addChannel(s, "t/one", "cdr", {{"k", "v"}});
  const auto c2 = w.addChannel(0, "t/two", "cdr");
  for (std::uint32_t i = 0; i < 20; ++i)
    w.addMessage(i % 2 ? c2 : c1, i, 1000 + i, 900 + i, std::string(4 + i, static_cast<char>(i)));
  REQUIRE(w.finish());
  const std::string b = os.str();
  const std::string magic("\x89MCAP0\r\n", 8);
  REQUIRE(b.substr(0, 8) == magic);
  REQUIRE(b.substr(b.size() - 8) == magic);

  const auto all = records(b, 8, b.size() - 8);
  CHECK(all.front().op == 0x01);
  const Rec footer = all.back();
  REQUIRE(footer.op == 0x02);
  const std::size_t summary = u(b, footer.content, 8), offsets = u(b, footer.content + 8, 8);
  CHECK(u(b, footer.content + 16, 4) == crcOf(b, summary, footer.content + 16));

  std::size_t messages = 0, chunks = 0, data_end = 0;
  for (const auto& r : all) {
    if (r.op == 0x06) {  // chunk: its records are messages; its CRC is theirs
      ++chunks;
      const std::size_t size = u(b, r.content + 16, 8);
      CHECK(u(b, r.content + 28, 4) == 0);     // compression: "" (none)
      CHECK(u(b, r.content + 32, 8) == size);  // the records' length
      const std::size_t rec0 = r.content + 40;
      CHECK(u(b, r.content + 24, 4) == crcOf(b, rec0, rec0 + size));
      for (const auto& m : records(b, rec0, rec0 + size)) {
        CHECK(m.op == 0x05);
        ++messages;
      }
    }
    if (r.op == 0x0F) {
      data_end = r.at;
      CHECK(u(b, r.content, 4) == crcOf(b, 0, r.at));  // magic and header included
    }
  }
  CHECK(messages == 20);
  CHECK(chunks >= 3);
  CHECK(summary == data_end + 9 + 4);

  // Summary: schema, channels, statistics, chunk indexes; each group found by its offset.
  std::map<int, std::pair<std::size_t, std::size_t>> groups;
  for (const auto& r : records(b, offsets, footer.at)) {
    REQUIRE(r.op == 0x0E);
    groups[static_cast<unsigned char>(b[r.content])] = {u(b, r.content + 1, 8),
                                                        u(b, r.content + 9, 8)};
  }
  CHECK(groups.size() == 4);
  for (int op : {0x03, 0x04, 0x0B, 0x08}) CHECK(groups.count(op) == 1);
  const auto [st, st_len] = groups[0x0B];
  CHECK(st_len == 9 + u(b, st + 1, 8));
  CHECK(u(b, st + 9, 8) == 20);  // message_count
  std::size_t indexed = 0;
  for (const auto& r : records(b, groups[0x08].first, groups[0x08].first + groups[0x08].second)) {
    // chunk index: start, end, chunk offset, chunk length, then message index offsets
    const std::size_t chunk = u(b, r.content + 16, 8);
    CHECK(static_cast<unsigned char>(b[chunk]) == 0x06);
    CHECK(u(b, r.content + 24, 8) == 9 + u(b, chunk + 1, 8));
    const std::size_t map_len = u(b, r.content + 32, 4);
    for (std::size_t p = r.content + 36; p < r.content + 36 + map_len; p += 10) {
      const std::size_t mi = u(b, p + 2, 8);
      CHECK(static_cast<unsigned char>(b[mi]) == 0x07);
      CHECK(u(b, mi + 9, 2) == u(b, p, 2));  // the index of the channel the map names
      indexed += u(b, mi + 11, 4) / 16;
    }
  }
  CHECK(indexed == 20);
}
