// hexapod-log's plot axes and name checks, on a recording made here: the x axis of a lockstep
// run is the simulated time of each sample's step (not when the recorder got it), a run that
// is not lockstep plots source time; units and axis names; wrong names listed closest first;
// a path that is no recording refused.
#include <catch2/catch.hpp>

#include <fastrtps/rtps/common/SerializedPayload.h>

#include <cmath>
#include <fstream>

#include <hexapod/idl/PlatformStatePubSubTypes.h>
#include <hexapod/idl/SensorLengthsPubSubTypes.h>
#include <hexapod/idl/SimPubSubTypes.h>
#include <hexapod/idl/register_types.hpp>

#include "cdr_payload.hpp"
#include "commands.hpp"
#include "hexapod/telemetry/writer.hpp"
#include "plot_time.hpp"
#include "temp_dir.hpp"

using namespace hexapod::telemetry;
using namespace hexapod::log;
namespace fs = std::filesystem;

namespace {

constexpr std::int64_t kT0 = 1'700'000'000'000'000'000;

pb::Record sample(const std::string& topic, const std::string& type, const std::string& payload,
                  std::uint64_t seq, std::int64_t source_ns, std::int64_t reception_ns) {
  pb::Record r;
  auto* s = r.mutable_sample();
  s->set_topic(topic);
  s->set_type_name(type);
  s->set_writer_guid(std::string(15, '\1') + static_cast<char>(topic.size()));
  s->set_sequence(seq);
  s->set_source_ns(source_ns);
  s->set_reception_ns(reception_ns);
  s->set_payload(payload);
  return r;
}

// Ten simulator steps of 1 ms simulated time; in wall time the steps are 7 ms apart with a
// jitter, and the recorder receives each sample another 0..3 ms later.
void makeRun(const fs::path& dir, bool lockstep) {
  hexapod::idl::registerAllTypes();
  SegmentWriterOptions o;
  o.directory = dir.string();
  o.fsync_on_rotate = false;
  SegmentWriter w(o, {}, 0);
  REQUIRE(w.ok());
  for (const char* t : {"hexapod::msg::SensorLengths", "hexapod::msg::SimSensorReadings",
                        "hexapod::msg::PlatformState"}) {
    pb::TypeDefinition def;
    REQUIRE(describeType(t, def));
    w.addType(def, 0);
  }
  for (std::uint64_t step = 1; step <= 10; ++step) {
    const std::int64_t wall = kT0 + static_cast<std::int64_t>(step * 7'000'000 + step % 3 * 1'000);
    hexapod::msg::SimSensorReadings r;
    r.header().source_seq(step);
    r.header().source_time_ns(static_cast<std::uint64_t>(wall));
    r.sim_time_ns(step * 1'000'000);
    r.lockstep(lockstep);
    REQUIRE(w.write(
        sample("hexapod/sim/SensorReadings", "hexapod::msg::SimSensorReadings",
               payloadOf<hexapod::msg::SimSensorReadingsPubSubType>(r), step, wall, wall + 100'000),
        0));
    hexapod::msg::SensorLengths l;
    l.header().source_seq(step);
    l.header().source_time_ns(static_cast<std::uint64_t>(wall));
    l.length_m()[0] = 1.0 + step * 1e-6;
    const std::int64_t rx = wall + static_cast<std::int64_t>(step % 4) * 1'000'000;
    REQUIRE(
        w.write(sample("hexapod/SensorLengths", "hexapod::msg::SensorLengths",
                       payloadOf<hexapod::msg::SensorLengthsPubSubType>(l), step, wall + 500, rx),
                0));
    hexapod::msg::PlatformState p;
    p.pose().position_m()[0] = 1e-3 * static_cast<double>(step);
    REQUIRE(w.write(sample("hexapod/PlatformState", "hexapod::msg::PlatformState",
                           payloadOf<hexapod::msg::PlatformStatePubSubType>(p), step, wall, wall),
                    0));
  }
}

std::vector<double> times(Recording& rec, TimeBase base, TimeBase* chosen = nullptr) {
  const auto& dec = topicDecoder(rec, "hexapod/SensorLengths");
  SampleClock clock(rec, dec, base);
  if (chosen) *chosen = clock.base();
  std::vector<double> out;
  std::vector<FieldValue> values;
  rec.forEachSample(
      {}, [](const std::string& t) { return t == "hexapod/SensorLengths"; },
      [&](const pb::Sample& s, double) {
        dec.decode(reinterpret_cast<const std::uint8_t*>(s.payload().data()), s.payload().size(),
                   values);
        out.push_back(clock.seconds(s, values));
        return true;
      });
  return out;
}

}  // namespace

TEST_CASE("plots of a lockstep run use simulated time, others the source time",
          "[telemetry][log]") {
  TempDir dir("axes");
  SECTION("lockstep") {
    makeRun(dir.path, true);
    Recording rec(dir.path.string());
    TimeBase chosen = TimeBase::Auto;
    const auto t = times(rec, TimeBase::Auto, &chosen);
    CHECK(chosen == TimeBase::Sim);
    REQUIRE(t.size() == 10);
    for (std::size_t k = 0; k < t.size(); ++k) CHECK(t[k] == Approx(k * 1e-3).margin(1e-12));
    // Reception time: wall steps of 7 ms plus the recorder's 0..3 ms delay, not even.
    const auto rx = times(rec, TimeBase::Reception);
    CHECK(rx[1] - rx[0] == Approx(8.001e-3).margin(1e-9));
    CHECK(rx[3] - rx[2] == Approx(4.001e-3).margin(1e-9));
  }
  SECTION("not lockstep: the header's source time") {
    makeRun(dir.path, false);
    Recording rec(dir.path.string());
    TimeBase chosen = TimeBase::Auto;
    const auto t = times(rec, TimeBase::Auto, &chosen);
    CHECK(chosen == TimeBase::Source);
    REQUIRE(t.size() == 10);
    CHECK(t[1] == Approx(7.001e-3).margin(1e-9));
    CHECK(t[9] == Approx(63e-3).margin(1e-9));
  }
}

TEST_CASE("display units follow --unit, else the span of the values", "[telemetry][log]") {
  const UnitChoice none;
  CHECK(displayUnit("m", {1.000, 1.005}, none).name == "mm");
  CHECK(displayUnit("m", {1.000, 1.005}, none).factor == Approx(1e3));
  CHECK(displayUnit("m", {1.0, 1.0 + 2e-6}, none).name == "um");
  CHECK(displayUnit("rad", {0, 5e-5}, none).name == "urad");
  CHECK(displayUnit("rad/s", {0, 0.5}, none).name == "deg/s");
  CHECK(displayUnit("N", {0, 5}, none).name == "N");
  const UnitChoice mine = parseUnits({"um", "arcsec"});
  CHECK(displayUnit("m/s", {0, 1}, mine).name == "um/s");
  CHECK(displayUnit("rad", {0, 1}, mine).factor == Approx(206264.806));
  CHECK_THROWS_AS(parseUnits({"parsec"}), UsageError);
  CHECK_THROWS_AS(parseUnits({"mm", "um"}), UsageError);
}

TEST_CASE("pose members plot under their axis names", "[telemetry][log]") {
  CHECK(plotName("estimated.translation_m[0]") == "estimated.x");
  CHECK(plotName("target.rotation_rad[2]") == "target.rz");
  CHECK(plotName("pose.position_m[1]") == "pose.y");
  CHECK(plotName("pose.quaternion[0]") == "pose.qw");
  CHECK(plotName("length_m[3]") == "length_m[3]");
  CHECK(plotName("workspace_translation_m[0]") == "workspace_translation_m[0]");
}

TEST_CASE("wrong names are answered with the real ones, closest first", "[telemetry][log]") {
  CHECK(closestFirst("hexapod/Platformstate",
                     {"hexapod/Health", "hexapod/PlatformState", "hexapod/Setpoint"})
            .front() == "hexapod/PlatformState");
  CHECK(closestList("b", {"a", "b", "c"}, 2) == "b, a, and 1 more");
  TempDir dir("names");
  makeRun(dir.path, true);
  Recording rec(dir.path.string());
  const auto& dec = topicDecoder(rec, "hexapod/SensorLengths");
  CHECK_NOTHROW(checkFields(dec, "hexapod/SensorLengths", {"length_m", "header.source_seq"}));
  try {
    checkFields(dec, "hexapod/SensorLengths", {"lenght_m"});
    FAIL("a wrong field was accepted");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find("closest first): length_m,") != std::string::npos);
  }
  // The plot names the `fields` verb shows select too, as the field paths they stand for.
  const auto& pose = topicDecoder(rec, "hexapod/PlatformState");
  CHECK(checkFields(pose, "hexapod/PlatformState", {"pose.x", "pose.qw", "header"}) ==
        std::vector<std::string>{"pose.position_m[0]", "pose.quaternion[0]", "header"});
  CHECK_THROWS_AS(checkFields(pose, "hexapod/PlatformState", {"pose.w"}), std::runtime_error);
  const std::string why = noTopic(rec, "hexapod/SensorLength");
  CHECK(why.find("closest first): hexapod/SensorLengths, ") != std::string::npos);
  CHECK_THROWS_AS(topicDecoder(rec, "nope"), std::runtime_error);
}

TEST_CASE("a path that is no recording is refused", "[telemetry][log]") {
  TempDir dir("none");
  CHECK_THROWS_AS(Recording(dir.path.string()), NotARecording);
  CHECK_THROWS_AS(Recording((dir.path / "missing").string()), NotARecording);
  std::ofstream(dir.path / "notes.txt") << "not a segment\n";
  CHECK_THROWS_AS(Recording((dir.path / "notes.txt").string()), NotARecording);
}
