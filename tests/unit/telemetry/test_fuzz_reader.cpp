// No input file can hang or crash hexapod-log: a real recording (types as TypeObjects, samples
// of three project types) is truncated at many cut points, bit-flipped at many positions, and
// rewritten with well-framed but crafted records (a stored type cut short, absurd lengths,
// damaged payloads); each file goes through hexapod-log's own reading code (Recording, from
// tools/hexapod-log-src) and the TypeDecoder, and a few through the hexapod-log binary under
// `timeout`. Every case must end in a clean (possibly partial) read or in errors that name the
// file and a byte offset. Seeds are fixed. A watchdog aborts the run, naming the case, if one
// case takes more than a minute (a hang), so the bound holds without timing assertions.
#include <catch2/catch.hpp>

#include <fastrtps/rtps/common/SerializedPayload.h>
#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <random>
#include <thread>

#include <hexapod/idl/HealthPubSubTypes.h>
#include <hexapod/idl/PlatformStatePubSubTypes.h>
#include <hexapod/idl/SensorLengthsPubSubTypes.h>
#include <hexapod/idl/register_types.hpp>

#include "cdr_payload.hpp"
#include "hexapod/telemetry/framing.hpp"
#include "hexapod/telemetry/type_decoder.hpp"
#include "hexapod/telemetry/writer.hpp"
#include "recording.hpp"
#include "temp_dir.hpp"

using namespace hexapod::telemetry;
namespace fs = std::filesystem;

namespace {

// Aborts the process if a case does not finish within a minute.
class Watchdog {
 public:
  Watchdog() : thread_([this] { run(); }) {}
  ~Watchdog() {
    done_ = true;
    thread_.join();
  }
  void start(const std::string& name) {
    std::lock_guard<std::mutex> l(m_);
    name_ = name;
    since_ = std::chrono::steady_clock::now();
  }

 private:
  void run() {
    while (!done_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      std::lock_guard<std::mutex> l(m_);
      if (std::chrono::steady_clock::now() - since_ > std::chrono::seconds(60)) {
        std::fprintf(stderr, "fuzz: case '%s' did not finish within 60 s (hang)\n", name_.c_str());
        std::abort();
      }
    }
  }
  std::mutex m_;
  std::string name_ = "start";
  std::chrono::steady_clock::time_point since_ = std::chrono::steady_clock::now();
  std::atomic<bool> done_{false};
  std::thread thread_;
};

pb::Record sample(const std::string& topic, const std::string& type, const std::string& payload,
                  std::uint64_t seq) {
  pb::Record r;
  auto* s = r.mutable_sample();
  s->set_topic(topic);
  s->set_type_name(type);
  s->set_writer_guid(std::string(15, '\1') + '\3');
  s->set_sequence(seq);
  s->set_source_ns(1'700'000'000'000'000'000 + static_cast<std::int64_t>(seq) * 1'000'000);
  s->set_reception_ns(s->source_ns() + 50'000);
  s->set_payload(payload);
  return r;
}

// A small recording: three types, 30 samples; returns the segment's bytes.
std::string makeRecording(const fs::path& dir) {
  hexapod::idl::registerAllTypes();
  SegmentWriterOptions o;
  o.directory = dir.string();
  o.fsync_on_rotate = false;
  std::string seg;
  {
    SegmentWriter w(o, {}, 0);
    REQUIRE(w.ok());
    for (const char* t :
         {"hexapod::msg::SensorLengths", "hexapod::msg::PlatformState", "hexapod::msg::Health"}) {
      pb::TypeDefinition def;
      REQUIRE(describeType(t, def));
      w.addType(def, 0);
    }
    for (std::uint64_t i = 1; i <= 10; ++i) {
      hexapod::msg::SensorLengths a;
      a.header().source_seq(i);
      a.length_m()[2] = 0.5 + i * 1e-6;
      a.status()[3] = hexapod::msg::CHANNEL_STALE;
      REQUIRE(w.write(sample("hexapod/SensorLengths", "hexapod::msg::SensorLengths",
                             payloadOf<hexapod::msg::SensorLengthsPubSubType>(a), i),
                      0));
      hexapod::msg::PlatformState b;
      b.reason("reason " + std::to_string(i));
      REQUIRE(w.write(sample("hexapod/PlatformState", "hexapod::msg::PlatformState",
                             payloadOf<hexapod::msg::PlatformStatePubSubType>(b), i),
                      0));
      hexapod::msg::Health h;
      h.service("svc");
      h.text(std::string(i * 10, 'x'));
      REQUIRE(w.write(sample("hexapod/Health", "hexapod::msg::Health",
                             payloadOf<hexapod::msg::HealthPubSubType>(h), i),
                      0));
    }
    seg = w.currentFile();
  }
  std::ifstream in(seg, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return bytes;
}

struct Outcome {
  std::uint64_t samples = 0, decoded = 0, decode_errors = 0, issues = 0, type_errors = 0;
};

// What hexapod-log export/info do with a file: every record, every sample decoded. Any error
// must name the file and an offset; anything else escaping is a failure.
Outcome readThrough(const std::string& file) {
  Outcome out;
  hexapod::log::Recording rec(file);
  std::vector<FieldValue> values;
  std::set<std::string> failed_types;
  rec.forEachSample(
      {}, [](const std::string&) { return true; },
      [&](const pb::Sample& s, double) {
        ++out.samples;
        const TypeDecoder* dec = rec.decoder(s.type_name());
        if (dec == nullptr) {
          if (failed_types.insert(s.type_name()).second) {
            ++out.type_errors;
            const std::string why = rec.why(s.type_name());
            INFO(why);
            // Either no definition survived, or the one found names where it was read.
            CHECK(
                (why.find("no type definition") != std::string::npos ||
                 (why.find(file) != std::string::npos && why.find("offset") != std::string::npos)));
          }
          return true;
        }
        try {
          dec->decode(reinterpret_cast<const std::uint8_t*>(s.payload().data()), s.payload().size(),
                      values);
          ++out.decoded;
        } catch (const DecodeError& e) {
          ++out.decode_errors;
          const std::string where = rec.where();
          CHECK(where.find(file) != std::string::npos);
          CHECK(where.find("offset") != std::string::npos);
        }
        return true;
      });
  for (const auto& is : rec.issues()) {
    ++out.issues;
    CHECK(is.file == file);
    CHECK(is.describe().find("offset") != std::string::npos);
  }
  return out;
}

void writeFile(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// The frames of a segment: (offset, payload length) of each.
std::vector<std::pair<std::size_t, std::size_t>> frames(const std::string& bytes) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  std::size_t pos = 0;
  while (pos + kFrameHeaderSize <= bytes.size()) {
    std::uint32_t len = 0;
    std::memcpy(&len, bytes.data() + pos + 4, 4);
    out.emplace_back(pos, len);
    pos += kFrameHeaderSize + len;
  }
  return out;
}

// The recording with record k replaced by `record` (re-framed with a valid CRC).
std::string replaceRecord(const std::string& bytes, std::size_t k, const std::string& payload) {
  const auto f = frames(bytes);
  std::string out = bytes.substr(0, f[k].first);
  appendFrame(out, payload);
  out += bytes.substr(f[k].first + kFrameHeaderSize + f[k].second);
  return out;
}

int runLog(const std::vector<std::string>& args, std::string& err) {
  const std::string errf =
      (fs::temp_directory_path() / ("hexapod-fuzz-err-" + std::to_string(::getpid()))).string();
  std::string cmd = "timeout -s KILL 20 " + std::string(HEXAPOD_LOG_BIN);
  for (const auto& a : args) cmd += " '" + a + "'";
  cmd += " >/dev/null 2>" + errf;
  const int st = std::system(cmd.c_str());
  std::ifstream in(errf);
  err.assign((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::remove(errf);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

}  // namespace

TEST_CASE("damaged recordings end in errors with file and offset, never a hang or crash",
          "[telemetry][fuzz]") {
  TempDir dir("fuzz");
  const fs::path work = dir.path / "rec";
  fs::create_directories(work);
  const std::string good = makeRecording(work);
  const fs::path file = work / "rec-fuzz-00000.hxr";
  Watchdog dog;

  SECTION("the intact recording decodes completely") {
    writeFile(file, good);
    const Outcome o = readThrough(file.string());
    CHECK(o.samples == 30);
    CHECK(o.decoded == 30);
    CHECK(o.issues == 0);
  }
  SECTION("truncated at many cut points: a clean partial read") {
    std::mt19937 rng(1);
    std::vector<std::size_t> cuts;
    for (std::size_t c = 0; c < std::min<std::size_t>(good.size(), 3000); c += 7) cuts.push_back(c);
    for (int k = 0; k < 200; ++k) cuts.push_back(rng() % good.size());
    for (const auto c : cuts) {
      dog.start("cut at " + std::to_string(c));
      writeFile(file, good.substr(0, c));
      const Outcome o = readThrough(file.string());
      CHECK(o.decode_errors == 0);  // a record is whole or not read
    }
  }
  SECTION("bit flips at many positions: the CRC catches them") {
    std::mt19937 rng(2);
    for (int k = 0; k < 600; ++k) {
      const std::size_t pos = rng() % good.size();
      dog.start("bit flip at " + std::to_string(pos));
      std::string b = good;
      b[pos] = static_cast<char>(b[pos] ^ (1u << (rng() % 8)));
      writeFile(file, b);
      const Outcome o = readThrough(file.string());
      CHECK(o.samples <= 30);
      CHECK(o.issues >= 1);  // a flipped bit is never read as good data
    }
  }
  SECTION("well-framed records with damaged types and payloads: errors, not crashes") {
    const auto f = frames(good);
    std::mt19937 rng(3);
    std::size_t typed = 0;
    for (std::size_t k = 0; k < f.size(); ++k) {
      pb::Record r;
      REQUIRE(r.ParseFromString(good.substr(f[k].first + kFrameHeaderSize, f[k].second)));
      for (int variant = 0; variant < 40; ++variant) {
        dog.start("record " + std::to_string(k) + " variant " + std::to_string(variant));
        pb::Record m = r;
        pb::TypeDefinition* t = m.has_type() ? m.mutable_type() : nullptr;
        if (t && t->type_objects_size() > 0) {
          ++typed;
          auto* e = t->mutable_type_objects(static_cast<int>(rng() % t->type_objects_size()));
          std::string* field = (variant % 2) ? e->mutable_object() : e->mutable_identifier();
          switch (variant % 5) {
            case 0:
              field->resize(field->size() * (rng() % 100) / 100);
              break;  // cut short
            case 1:
              (*field)[rng() % field->size()] ^= static_cast<char>(1u << (rng() % 8));
              break;
            case 2:
              std::memset(field->data() + rng() % field->size(), 0xFF, 1);
              break;  // absurd length bytes
            case 3:
              t->mutable_type_objects()->DeleteSubrange(
                  static_cast<int>(rng() % t->type_objects_size()), 1);
              break;
            case 4:
              field->assign(std::string(70'000, '\x7f'));
              break;  // over the size bound
          }
        } else if (m.has_sample()) {
          std::string* p = m.mutable_sample()->mutable_payload();
          switch (variant % 4) {
            case 0:
              p->resize(rng() % (p->size() + 1));
              break;
            case 1:
              (*p)[4 + rng() % (p->size() - 4)] ^= static_cast<char>(1u << (rng() % 8));
              break;
            case 2: {  // four 0xFF bytes (an absurd length) inside the body
              const std::size_t n = std::min<std::size_t>(4, p->size() - 4);
              std::memset(p->data() + 4 + rng() % (p->size() - 4 - n + 1), 0xFF, n);
              break;
            }
            case 3:
              (*p)[1] = static_cast<char>(rng());
              break;  // encapsulation
          }
        } else {
          continue;
        }
        const std::string b = replaceRecord(good, k, m.SerializeAsString());
        writeFile(file, b);
        readThrough(file.string());
      }
    }
    CHECK(typed > 0);
  }
  SECTION("a few through the hexapod-log binary, each within `timeout`") {
    // A type record cut short (well framed), a payload with absurd sequence/string lengths,
    // and a file cut inside a record.
    const auto f = frames(good);
    std::vector<std::string> files;
    for (std::size_t k = 0; k < f.size(); ++k) {
      pb::Record r;
      REQUIRE(r.ParseFromString(good.substr(f[k].first + kFrameHeaderSize, f[k].second)));
      if (r.has_type() && r.type().type_name() == "hexapod::msg::SensorLengths") {
        auto* obj = r.mutable_type()->mutable_type_objects(0)->mutable_object();
        obj->resize(obj->size() / 2);
        files.push_back(replaceRecord(good, k, r.SerializeAsString()));
      }
      if (r.has_sample() && r.sample().type_name() == "hexapod::msg::Health" && files.size() < 2) {
        std::string* p = r.mutable_sample()->mutable_payload();
        std::memset(p->data() + 4, 0xFF, 4);  // string length 4 G
        files.push_back(replaceRecord(good, k, r.SerializeAsString()));
      }
    }
    files.push_back(good.substr(0, good.size() * 2 / 3));
    REQUIRE(files.size() == 3);
    // Which commands must report the damage: the cut type (info, and exporting its topic); the
    // damaged Health payload (exporting Health). The cut file only loses its tail.
    const std::vector<std::vector<bool>> reports = {
        {true, true, false}, {false, false, true}, {false, false, false}};
    for (std::size_t k = 0; k < files.size(); ++k) {
      dog.start("binary case " + std::to_string(k));
      writeFile(file, files[k]);
      // HEXAPOD_FUZZ_KEEP=DIR keeps these files for a look with the binary by hand.
      if (const char* keep = std::getenv("HEXAPOD_FUZZ_KEEP")) {
        fs::copy_file(file, fs::path(keep) / ("binary-case-" + std::to_string(k) + ".hxr"),
                      fs::copy_options::overwrite_existing);
      }
      std::size_t c = 0;
      for (const auto& cmd :
           {std::vector<std::string>{"info", file.string()},
            std::vector<std::string>{"export", file.string(), "--topic", "hexapod/SensorLengths",
                                     "--no-progress"},
            std::vector<std::string>{"export", file.string(), "--topic", "hexapod/Health",
                                     "--format", "jsonl", "--no-progress"}}) {
        std::string err;
        const int rc = runLog(cmd, err);
        INFO("case " << k << ": hexapod-log " << cmd[0] << " " << cmd.back() << " exit " << rc
                     << "\n"
                     << err);
        CHECK(rc < 128);  // neither killed by `timeout` nor by a signal
        if (reports[k][c++]) {
          CHECK(err.find(file.string()) != std::string::npos);
          CHECK(err.find("offset") != std::string::npos);
        }
      }
    }
  }
}
