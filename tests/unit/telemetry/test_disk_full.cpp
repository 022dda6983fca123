// The recording writer on a really full filesystem (a 64 KiB tmpfs, not a file-size limit):
// the write that fails says ENOSPC, the file stays readable up to its last whole record, a retry
// while full leaves no empty segment behind, and writing resumes in a new segment once there is
// space. Needs root for the mount: without it (or where mounting is not allowed) it says so and
// checks nothing.
#include <catch2/catch.hpp>

#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "hexapod/telemetry/reader.hpp"
#include "hexapod/telemetry/writer.hpp"
#include "temp_dir.hpp"

using namespace hexapod::telemetry;
namespace fs = std::filesystem;

namespace {

pb::Record sample(std::uint64_t seq) {
  pb::Record r;
  auto* s = r.mutable_sample();
  s->set_topic("SensorLengths");
  s->set_type_name("hexapod::msg::SensorLengths");
  s->set_writer_guid(std::string(16, '\x02'));
  s->set_sequence(seq);
  s->set_payload(std::string(200, static_cast<char>(seq & 0xFF)));
  return r;
}

std::vector<std::uint64_t> sequences(const std::string& dir, std::size_t& issues) {
  std::vector<std::uint64_t> out;
  issues = 0;
  for (const auto& f : listSegments(dir)) {
    SegmentReader r(f);
    pb::Record rec;
    while (r.next(rec))
      if (rec.has_sample()) out.push_back(rec.sample().sequence());
    issues += r.issues().size();
  }
  return out;
}

struct TmpfsMount {
  fs::path path;
  bool mounted = false;
  std::string why;
  TmpfsMount(const fs::path& p, const char* size) : path(p) {
    if (::geteuid() != 0) {
      why = "not root";
      return;
    }
    if (::mount("tmpfs", p.c_str(), "tmpfs", 0, size) != 0) {
      why = std::string("mount tmpfs: ") + std::strerror(errno);
      return;
    }
    mounted = true;
  }
  ~TmpfsMount() {
    if (mounted) ::umount2(path.c_str(), MNT_DETACH);
  }
};

}  // namespace

TEST_CASE("disk full: ENOSPC reported, data kept, no empty segments, new segment after",
          "[telemetry]") {
  TempDir dir("diskfull");
  TmpfsMount m(dir.path, "size=64k");
  if (!m.mounted) {
    WARN("skipped: " << m.why);
    return;
  }
  // Ballast, removed later to make room again.
  const fs::path ballast = dir.path / "ballast";
  {
    std::ofstream b(ballast, std::ios::binary);
    b << std::string(16 * 1024, 'b');
  }
  const fs::path rec_dir = dir.path / "rec";
  SegmentWriterOptions o;
  o.directory = rec_dir.string();
  o.flush_interval_s = 0;
  SegmentWriter w(o, {}, 0);
  REQUIRE(w.ok());
  std::uint64_t durable = 0;  // the last sequence handed to the kernel without error
  std::uint64_t seq = 0;
  while (seq < 100000) {
    ++seq;
    if (!w.write(sample(seq), 0) || !w.flush(0, true)) break;
    durable = seq;
  }
  REQUIRE(seq < 100000);
  CHECK(durable > 50);  // 64 KiB minus the ballast holds a few hundred 200-byte samples
  CHECK_FALSE(w.ok());
  CHECK(w.lastErrno() == ENOSPC);
  CHECK_THAT(w.lastError(), Catch::Matchers::Contains("No space left"));

  // Everything handed over before the failing write reads back, in order, without damage.
  std::size_t issues = 0;
  auto seqs = sequences(rec_dir.string(), issues);
  REQUIRE(seqs.size() == durable);
  CHECK(seqs.back() == durable);
  CHECK(issues == 0);

  // Retries while the disk is still full fail and leave no empty segment files.
  CHECK_FALSE(w.reopen(0));
  CHECK_FALSE(w.reopen(0));
  CHECK(w.lastErrno() == ENOSPC);
  CHECK(listSegments(rec_dir.string()).size() == 1);

  // Space again: a new segment, the old one untouched.
  fs::remove(ballast);
  REQUIRE(w.reopen(0));
  CHECK(w.write(sample(seq + 1), 0));
  CHECK(w.flush(0, true));
  w.close();
  CHECK(listSegments(rec_dir.string()).size() == 2);
  seqs = sequences(rec_dir.string(), issues);
  REQUIRE(seqs.size() == durable + 1);
  CHECK(seqs.back() == seq + 1);
  CHECK(issues == 0);
}
