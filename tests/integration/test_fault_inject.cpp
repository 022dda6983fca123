// Fault injection over the real topic: `hexapodctl fault` (a separate process, as an engineer
// would type it) -> hexapod/sim/Fault -> hexapod_sim, checked on the simulator's own outputs.
// Lockstep on domain 172: what is asserted (an offset on one channel, cleared on that channel
// only) does not depend on how busy the machine is. The platform stays disabled (braked), so the
// reading minus the true length is the injected offset plus quantisation and noise (< 1 um).
#include "tcs_helpers.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <mutex>
#include <optional>

namespace hexapod {

using Catch::Matchers::Contains;
using test::hexapodctl;

namespace {

constexpr int kDomain = 172;

// Reading minus true length per channel, from a readings and a truth sample of the same step.
class Offsets {
 public:
  explicit Offsets(dds::Node& node)
      : readings_(node.reader<msg::SimSensorReadings>(
            dds::topic::kSimSensorReadings, dds::qos::kLoop,
            [this](const msg::SimSensorReadings& r, const dds::fdds::SampleInfo&) {
              std::lock_guard<std::mutex> l(m_);
              reading_ = r;
              update();
            })),
        truth_(node.reader<msg::SimTruth>(
            dds::topic::kSimTruth, dds::qos::kLoop,
            [this](const msg::SimTruth& t, const dds::fdds::SampleInfo&) {
              std::lock_guard<std::mutex> l(m_);
              truth_sample_ = t;
              update();
            })) {}

  /// The offsets of a step newer than any seen before this call (waits up to 10 s).
  std::optional<std::array<double, 6>> next() {
    std::uint64_t after = 0;
    {
      std::lock_guard<std::mutex> l(m_);
      after = step_;
    }
    std::optional<std::array<double, 6>> out;
    dds::Monitor::waitUntil(
        [&] {
          std::lock_guard<std::mutex> l(m_);
          if (step_ <= after + 2) return false;  // a step that began after the call
          out = offsets_;
          return true;
        },
        std::chrono::seconds(10));
    return out;
  }

 private:
  void update() {  // under m_
    if (!reading_ || !truth_sample_ ||
        reading_->header().source_seq() != truth_sample_->header().source_seq())
      return;
    for (int i = 0; i < 6; ++i)
      offsets_[i] = reading_->length_m()[i] - truth_sample_->sensor_lengths_m()[i];
    step_ = reading_->header().source_seq();
  }
  std::mutex m_;
  std::optional<msg::SimSensorReadings> reading_;
  std::optional<msg::SimTruth> truth_sample_;
  std::array<double, 6> offsets_{};
  std::uint64_t step_ = 0;
  std::unique_ptr<dds::Reader<msg::SimSensorReadings>> readings_;
  std::unique_ptr<dds::Reader<msg::SimTruth>> truth_;
};

// After a fault command has been acknowledged the simulator applies it at its next step; a few
// steps later every sample shows it.
std::array<double, 6> settledOffsets(Offsets& o) {
  std::optional<std::array<double, 6>> x;
  for (int i = 0; i < 5; ++i) x = o.next();
  REQUIRE(x);
  return *x;
}

}  // namespace

TEST_CASE("hexapodctl fault: a jump on one channel, cleared on that channel only",
          "[integration][inject]") {
  test::System sys(kDomain, dds::ClockMode::Lockstep, "fault-inject");
  sys.start();
  REQUIRE(sys.ready());
  Offsets offsets(*sys.node);

  auto before = settledOffsets(offsets);
  for (int i = 0; i < 6; ++i) CHECK(std::abs(before[i]) < 5e-6);

  auto r = hexapodctl(kDomain, "fault sensor jump 3 500um");
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Contains("delivered") && Contains("channel 3"));
  auto x = settledOffsets(offsets);
  CHECK(x[2] == Approx(500e-6).margin(5e-6));
  for (int i : {0, 1, 3, 4, 5}) CHECK(std::abs(x[i]) < 5e-6);

  r = hexapodctl(kDomain, "fault sensor jump 5 -200um");
  INFO(r.out);
  REQUIRE(r.code == 0);
  x = settledOffsets(offsets);
  CHECK(x[2] == Approx(500e-6).margin(5e-6));
  CHECK(x[4] == Approx(-200e-6).margin(5e-6));

  // clear 3: channel 3's offset goes, channel 5's stays.
  r = hexapodctl(kDomain, "fault clear 3");
  INFO(r.out);
  REQUIRE(r.code == 0);
  x = settledOffsets(offsets);
  CHECK(std::abs(x[2]) < 5e-6);
  CHECK(x[4] == Approx(-200e-6).margin(5e-6));

  r = hexapodctl(kDomain, "fault clear all");
  INFO(r.out);
  REQUIRE(r.code == 0);
  x = settledOffsets(offsets);
  for (int i = 0; i < 6; ++i) CHECK(std::abs(x[i]) < 5e-6);

  // A bad value is refused before anything is sent.
  r = hexapodctl(kDomain, "fault sensor jump 3 5");
  CHECK(r.code == 2);
  CHECK_THAT(r.out, Contains("'5'"));
}

TEST_CASE("hexapodctl fault without a simulator: exit 4 naming the topic", "[integration]") {
  // Domain 173: nothing runs there.
  const auto r = hexapodctl(173, "fault sensor stuck 1 --timeout 1s");
  INFO(r.out);
  CHECK(r.code == 4);
  CHECK_THAT(r.out, Contains("hexapod/sim/Fault") && Contains("domain 173"));
}

}  // namespace hexapod
