// encoder_io's logic without DDS: per-channel validation (status bits, finite, range, rate of
// change, stale) and the driver + validator loop, with a fake driver.
#include "hexapod/io/encoder.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <deque>
#include <limits>

using namespace hexapod::io;

namespace {

EncoderLimits limits() {
  EncoderLimits l;
  l.min_length_m = 1.2;
  l.max_length_m = 1.6;
  l.max_rate_m_per_s = 0.05;  // 50 um per 1 ms step
  l.period_s = 1e-3;
  return l;
}

EncoderSample sample(std::uint64_t seq, double L = 1.4) {
  EncoderSample s;
  s.sequence = seq;
  s.length_m.fill(L);
  return s;
}

/// A bus that hands out queued samples; empty queue = timeout.
class FakeEncoderDriver final : public EncoderDriver {
 public:
  std::deque<EncoderSample> queue;
  int reads = 0;
  bool read(EncoderSample& out, std::chrono::nanoseconds) override {
    ++reads;
    if (queue.empty()) return false;
    out = queue.front();
    queue.pop_front();
    return true;
  }
  void interrupt() override {}
  std::string name() const override { return "fake"; }
};

}  // namespace

TEST_CASE("encoder validation: a good sample passes on every channel", "[io]") {
  EncoderValidator v(limits());
  const ChannelReport r = v.check(sample(1));
  CHECK(r.all_ok);
  CHECK(r.firstBad() == -1);
  for (auto s : r.status) CHECK(s == ChannelStatus::Ok);
}

TEST_CASE("encoder validation: each check flags only its own channel", "[io]") {
  EncoderValidator v(limits());
  REQUIRE(v.check(sample(1)).all_ok);
  EncoderSample s = sample(2);
  s.status[0] = 1;                                           // alarm bit
  s.length_m[1] = std::numeric_limits<double>::quiet_NaN();  // dropped
  s.length_m[2] = 1.61;                                      // above the stroke
  s.length_m[3] = 1.19;                                      // below
  s.length_m[4] = 1.4 + 60e-6;                               // 60 um in 1 ms > 50 um
  s.length_m[5] = 1.4 + 40e-6;                               // 40 um: fine
  const ChannelReport r = v.check(s);
  CHECK_FALSE(r.all_ok);
  CHECK(r.status[0] == ChannelStatus::DeviceError);
  CHECK(r.status[1] == ChannelStatus::NotFinite);
  CHECK(r.status[2] == ChannelStatus::OutOfRange);
  CHECK(r.status[3] == ChannelStatus::OutOfRange);
  CHECK(r.status[4] == ChannelStatus::RateExceeded);
  CHECK(r.status[5] == ChannelStatus::Ok);
  CHECK(r.firstBad() == 0);
}

TEST_CASE("encoder validation: status bits outside the error mask are warnings", "[io]") {
  EncoderLimits l = limits();
  l.status_error_mask = 0x1;  // bit0 alarm; bit1 warning is not an error
  EncoderValidator v(l);
  EncoderSample s = sample(1);
  s.status[2] = 0x2;
  CHECK(v.check(s).all_ok);
  s = sample(2);
  s.status[2] = 0x3;
  const auto r = v.check(s);
  CHECK(r.status[2] == ChannelStatus::DeviceError);
  CHECK(r.status[1] == ChannelStatus::Ok);
}

TEST_CASE("encoder validation: the allowed travel grows with the sequence gap", "[io]") {
  EncoderValidator v(limits());
  REQUIRE(v.check(sample(10)).all_ok);
  // 120 um after 3 steps (150 um allowed): fine; after 1 step it would not be.
  CHECK(v.check(sample(13, 1.4 + 120e-6)).all_ok);
  CHECK(v.check(sample(14, 1.4 + 240e-6)).status[0] == ChannelStatus::RateExceeded);
}

TEST_CASE("encoder validation: a jump the device does not flag stays rejected", "[io]") {
  // The plant's SensorFault::Jump: the reading jumps by an offset, status OK. Compared with
  // the previous sample only, the second sample at the jumped level would pass; compared with
  // the channel's last good value it is rejected until max_rate x elapsed covers the jump.
  EncoderValidator v(limits());
  REQUIRE(v.check(sample(1)).all_ok);
  const double jump = 1e-3;  // 1 mm: 20 ms of travel at 50 mm/s
  for (std::uint64_t k = 2; k <= 20; ++k) {
    EncoderSample s = sample(k);
    s.length_m[3] += jump;
    const auto r = v.check(s);
    INFO("step " << k);
    CHECK(r.status[3] == ChannelStatus::RateExceeded);
    CHECK(r.status[2] == ChannelStatus::Ok);
  }
}

TEST_CASE("encoder validation: a sample not newer than the last is stale", "[io]") {
  EncoderValidator v(limits());
  REQUIRE(v.check(sample(5)).all_ok);
  auto r = v.check(sample(5));
  CHECK(r.status[0] == ChannelStatus::Stale);
  CHECK_FALSE(r.all_ok);
  r = v.check(sample(4));
  CHECK(r.status[5] == ChannelStatus::Stale);
  CHECK(v.check(sample(6)).all_ok);  // and the next new one is fine again
}

TEST_CASE("encoder validation: reset forgets the rate references", "[io]") {
  EncoderValidator v(limits());
  REQUIRE(v.check(sample(1)).all_ok);
  CHECK_FALSE(v.check(sample(2, 1.45)).all_ok);
  v.reset();
  CHECK(v.check(sample(3, 1.45)).all_ok);
}

TEST_CASE("encoder limits are validated naming the field", "[io]") {
  EncoderLimits l = limits();
  l.max_length_m = 1.0;
  CHECK_THROWS_WITH(EncoderValidator(l), Catch::Contains("min_length_m"));
  l = limits();
  l.max_rate_m_per_s = 0;
  CHECK_THROWS_WITH(EncoderValidator(l), Catch::Contains("max_rate_m_per_s"));
  l = limits();
  l.period_s = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(EncoderValidator(l), Catch::Contains("period_s"));
}

TEST_CASE("encoder input: timeout, new samples judged, a resent sample forwarded unjudged",
          "[io]") {
  FakeEncoderDriver bus;
  EncoderInput in(bus, limits());
  CHECK(in.next(std::chrono::milliseconds(1)) == EncoderInput::Result::Timeout);
  bus.queue.push_back(sample(1));
  EncoderSample dropped = sample(2);
  dropped.length_m[4] = std::numeric_limits<double>::quiet_NaN();
  dropped.status[4] = 1;
  bus.queue.push_back(dropped);
  bus.queue.push_back(dropped);  // the lockstep simulator re-sends an unanswered step
  bus.queue.push_back(sample(3));
  REQUIRE(in.next(std::chrono::milliseconds(1)) == EncoderInput::Result::New);
  CHECK(in.report().all_ok);
  REQUIRE(in.next(std::chrono::milliseconds(1)) == EncoderInput::Result::New);
  CHECK(in.report().status[4] == ChannelStatus::DeviceError);
  // Bitwise the same (NaN included): a repeat, not a stale sample judged against itself.
  REQUIRE(in.next(std::chrono::milliseconds(1)) == EncoderInput::Result::Repeat);
  CHECK(in.report().status[4] == ChannelStatus::DeviceError);
  CHECK(in.report().status[0] == ChannelStatus::Ok);
  REQUIRE(in.next(std::chrono::milliseconds(1)) == EncoderInput::Result::New);
  CHECK(in.report().all_ok);
  CHECK(in.sample().sequence == 3);
  CHECK(in.badSamples() == 1);
}
