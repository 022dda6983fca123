// The recorder's config loader: the deployed file gives the documented settings; broken files
// (fixtures/recorder_*.pbtxt) give "<file>:<line>:<col>: <field>: <reason>" with the exact
// reason, on the line marked "<- broken"; the recorder's own options are checked as usage.
#include "recorder_config.hpp"

#include "hexapod/config/text_proto.hpp"

#include <catch2/catch.hpp>

#include "../support/marker_line.hpp"

#include <filesystem>
#include <fstream>

using namespace hexapod;

namespace {

const std::string kRoot = HEXAPOD_SOURCE_DIR;
std::string fixture(const std::string& name) {
  return kRoot + "/tests/unit/services/fixtures/" + name;
}

using test::lineOf;

hexapod::dds::ServiceArgs argsFor(const std::string& config) {
  hexapod::dds::ServiceArgs a;
  a.config_file = config;
  return a;
}

ConfigError loadError(const std::string& path) {
  hexapod::dds::ServiceContext ctx;
  try {
    recorder::loadRecorderConfig(argsFor(path), ctx);
  } catch (const ConfigError& e) {
    return e;
  }
  FAIL("no ConfigError for " << path);
  return ConfigError("", "");
}

}  // namespace

TEST_CASE("the deployed recorder config gives the documented settings", "[services][recorder]") {
  const std::string path = kRoot + "/deploy/services/recorder.pbtxt";
  hexapod::dds::ServiceContext ctx;
  const auto s = recorder::loadRecorderConfig(argsFor(path), ctx);
  CHECK(ctx.name == "recorder");
  CHECK(ctx.node.domain_id == 42);
  CHECK(ctx.node.participant_profile == "recorder.participant");
  CHECK(ctx.node.profile_file ==
        std::filesystem::path(kRoot + "/deploy/qos/recorder.xml").lexically_normal().string());
  CHECK(ctx.heartbeat_hz == 10);
  // The priority is the recording participant's, not the main thread's or Health's.
  CHECK(ctx.node.realtime_priority == 0);
  CHECK(s.realtime_priority == 5);
  CHECK(s.nice == -10);
  CHECK(s.reader_profile == "recorder.reader");
  CHECK(s.files.directory == "run/recordings");
  CHECK(s.files.max_segment_bytes == 256ull << 20);
  CHECK(s.files.max_segment_seconds == 600);
  CHECK(s.files.flush_interval_s == 0.2);
  CHECK(s.receive_batch_s == Approx(0.002));
  CHECK(s.queue_max_samples == 500000);
  CHECK(s.max_seconds == 0);
  CHECK(s.gettid_cache);
}

TEST_CASE("recorder options and the shared command line override the file",
          "[services][recorder]") {
  auto a = argsFor(kRoot + "/deploy/services/recorder.pbtxt");
  a.domain_id = 33;
  a.realtime_priority = 0;
  a.options = {{"--output", "/tmp/elsewhere"}, {"--seconds", "2.5"}};
  hexapod::dds::ServiceContext ctx;
  const auto s = recorder::loadRecorderConfig(a, ctx);
  CHECK(ctx.node.domain_id == 33);
  CHECK(s.realtime_priority == 0);
  CHECK(s.files.directory == "/tmp/elsewhere");
  CHECK(s.max_seconds == 2.5);

  a.clock = "lockstep";  // lockstep: no real-time priority anywhere
  a.realtime_priority = -1;
  CHECK(recorder::loadRecorderConfig(a, ctx).realtime_priority == 0);
}

TEST_CASE("bad recorder options are usage errors naming the option", "[services][recorder]") {
  for (const char* bad : {"5x", "0", "-1", "", "nan", "inf"}) {
    INFO(bad);
    auto a = argsFor(kRoot + "/deploy/services/recorder.pbtxt");
    a.options = {{"--seconds", bad}};
    hexapod::dds::ServiceContext ctx;
    try {
      recorder::loadRecorderConfig(a, ctx);
      FAIL("no UsageError");
    } catch (const hexapod::dds::UsageError& e) {
      CHECK(std::string(e.what()) ==
            std::string("--seconds ") + bad + ": must be a number of seconds > 0");
    }
  }
  auto a = argsFor(kRoot + "/deploy/services/recorder.pbtxt");
  a.options = {{"--output", ""}};
  hexapod::dds::ServiceContext ctx;
  CHECK_THROWS_WITH(recorder::loadRecorderConfig(a, ctx), "--output: needs a directory");
}

TEST_CASE("broken recorder configs name file, line, field and the exact reason",
          "[services][recorder]") {
  struct Case {
    const char* file;
    const char* field;
    std::string reason;
  };
  const Case cases[] = {
      {"recorder_bad_nice.pbtxt", "nice", "must be within -20..19"},
      {"recorder_bad_batch.pbtxt", "receive_batch_ms", "must be within 0..50 ms (0: no pause)"},
      {"recorder_bad_domain.pbtxt", "common.domain_id", "DDS domain id 300 outside 0..232"},
      {"recorder_idl_paths.pbtxt", "idl_paths",
       "Message type \"hexapod.config.RecorderConfig\" has no field named \"idl_paths\"."},
      {"recorder_old_format.pbtxt", "domain_id",
       "Message type \"hexapod.config.RecorderConfig\" has no field named \"domain_id\"."},
  };
  for (const Case& c : cases) {
    INFO(c.file);
    const std::string path = fixture(c.file);
    const ConfigError e = loadError(path);
    INFO(e.what());
    CHECK(e.file() == path);
    CHECK(e.field() == c.field);
    CHECK(e.line() == lineOf(path, "<- broken"));
    CHECK(e.column() > 0);
    CHECK(e.reason() == c.reason);
    const std::string prefix = path + ":" + std::to_string(e.line()) + ":" +
                               std::to_string(e.column()) + ": " + c.field + ": ";
    CHECK(std::string(e.what()) == prefix + c.reason);
  }
}

TEST_CASE("a recorder config without an output directory says so", "[services][recorder]") {
  const std::string path = fixture("recorder_no_output.pbtxt");
  const ConfigError e = loadError(path);
  INFO(e.what());
  CHECK(e.file() == path);
  CHECK(e.field() == "output_dir");
  CHECK(e.reason() == "missing (directory for the recording)");
  CHECK(e.line() == 0);
  CHECK(std::string(e.what()) == path + ": output_dir: missing (directory for the recording)");
}
