#include "hexapod/io/encoder.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace hexapod::io {

const char* toString(ChannelStatus s) noexcept {
  switch (s) {
    case ChannelStatus::Ok:
      return "ok";
    case ChannelStatus::OutOfRange:
      return "out of range";
    case ChannelStatus::RateExceeded:
      return "rate exceeded";
    case ChannelStatus::DeviceError:
      return "device error";
    case ChannelStatus::Stale:
      return "stale";
    case ChannelStatus::NotFinite:
      return "not finite";
  }
  return "?";
}

void validate(const EncoderLimits& l) {
  if (!std::isfinite(l.min_length_m) || !std::isfinite(l.max_length_m) || !(l.min_length_m > 0) ||
      !(l.max_length_m > l.min_length_m))
    throw std::invalid_argument("EncoderLimits.min_length_m/max_length_m (m): need 0 < min < max");
  if (!(l.max_rate_m_per_s > 0) || !std::isfinite(l.max_rate_m_per_s))
    throw std::invalid_argument("EncoderLimits.max_rate_m_per_s (m/s) must be finite and > 0");
  if (!(l.period_s > 0) || !std::isfinite(l.period_s))
    throw std::invalid_argument("EncoderLimits.period_s (s) must be finite and > 0");
}

int ChannelReport::firstBad() const noexcept {
  for (int n = 0; n < 6; ++n)
    if (status[static_cast<std::size_t>(n)] != ChannelStatus::Ok) return n;
  return -1;
}

EncoderValidator::EncoderValidator(const EncoderLimits& limits) : limits_(limits) {
  validate(limits_);
}

void EncoderValidator::reset() noexcept {
  have_last_ = false;
  have_ref_.fill(false);
}

ChannelReport EncoderValidator::check(const EncoderSample& s) noexcept {
  ChannelReport r;
  const bool stale = have_last_ && s.sequence <= last_sequence_;
  r.all_ok = true;
  for (std::size_t n = 0; n < 6; ++n) {
    const double L = s.length_m[n];
    ChannelStatus st = ChannelStatus::Ok;
    if ((s.status[n] & limits_.status_error_mask) != 0) {
      st = ChannelStatus::DeviceError;
    } else if (!std::isfinite(L)) {
      st = ChannelStatus::NotFinite;
    } else if (stale) {
      st = ChannelStatus::Stale;
    } else if (L < limits_.min_length_m || L > limits_.max_length_m) {
      st = ChannelStatus::OutOfRange;
    } else if (have_ref_[n]) {
      const double dt = static_cast<double>(s.sequence - ref_sequence_[n]) * limits_.period_s;
      if (std::abs(L - ref_length_[n]) > limits_.max_rate_m_per_s * dt)
        st = ChannelStatus::RateExceeded;
    }
    if (st == ChannelStatus::Ok) {
      have_ref_[n] = true;
      ref_length_[n] = L;
      ref_sequence_[n] = s.sequence;
    }
    r.status[n] = st;
    r.all_ok = r.all_ok && st == ChannelStatus::Ok;
  }
  if (!stale) {
    have_last_ = true;
    last_sequence_ = s.sequence;
  }
  return r;
}

namespace {
// Bit patterns, not values: a resent sample with a NaN channel is still the same sample
// (NaN != NaN).
bool sameBits(const std::array<double, 6>& a, const std::array<double, 6>& b) {
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  return true;
}
}  // namespace

EncoderInput::EncoderInput(EncoderDriver& driver, const EncoderLimits& limits)
    : driver_(driver), validator_(limits) {}

EncoderInput::Result EncoderInput::next(std::chrono::nanoseconds timeout) {
  if (!driver_.read(sample_, timeout)) return Result::Timeout;
  if (have_previous_ && sample_.sequence == previous_.sequence &&
      sameBits(sample_.length_m, previous_.length_m) && sample_.status == previous_.status)
    return Result::Repeat;  // the same sample again: not judged against itself, report unchanged
  report_ = validator_.check(sample_);
  if (!report_.all_ok) ++bad_samples_;
  previous_ = sample_;
  have_previous_ = true;
  return Result::New;
}

}  // namespace hexapod::io
