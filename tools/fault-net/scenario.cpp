#include "scenario.hpp"

#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace hexapod::faultprobe {

namespace {

using Clock = std::chrono::steady_clock;

// Setpoints kept for the path: 0.5 s at 1 kHz, more than the truth ever lags behind.
constexpr std::size_t kPathPoints = 500;

double distanceUm(const msg::PlatformPose& a, const msg::PlatformPose& b) {
  double s = 0;
  for (int i = 0; i < 3; ++i) s += std::pow(a.position_m()[i] - b.position_m()[i], 2);
  return std::sqrt(s) * 1e6;
}

double angleUrad(const msg::PlatformPose& a, const msg::PlatformPose& b) {
  double dot = 0;
  for (int i = 0; i < 4; ++i) dot += a.quaternion()[i] * b.quaternion()[i];
  return 2 * std::acos(std::min(1.0, std::abs(dot))) * 1e6;
}

// stdout of `cmd` and its exit code.
std::pair<int, std::string> capture(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return {-1, out};
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st), out};
}

}  // namespace

int Result::print(const std::string& note) const {
  nlohmann::json j = {{"name", name},
                      {"detected", detected},
                      {"detect_ms", std::round(detect_ms * 1000) / 1000},
                      {"excursion_um", std::round(excursion_um * 1000) / 1000},
                      {"excursion_urad", std::round(excursion_urad * 1000) / 1000},
                      {"held", held},
                      {"recorded", recorded},
                      {"recovered", recovered},
                      {"clock", clock},
                      {"note", note}};
  std::cout << j.dump() << std::endl;
  return detected && held && recorded && recovered ? 0 : 1;
}

Observer::Observer(dds::Node& node)
    : drive_in_(node.reader<msg::SimActuatorDrive>(
          dds::topic::kSimActuatorDrive, dds::qos::kLoop,
          [this](const msg::SimActuatorDrive& d, const dds::fdds::SampleInfo&) { onDrive(d); })),
      truth_in_(node.reader<msg::SimTruth>(
          dds::topic::kSimTruth, dds::qos::kLoop,
          [this](const msg::SimTruth& t, const dds::fdds::SampleInfo&) { onTruth(t); })),
      setpoint_in_(
          node.reader<msg::Setpoint>(dds::topic::kSetpoint, dds::qos::kLoop,
                                     [this](const msg::Setpoint& s, const dds::fdds::SampleInfo&) {
                                       const auto now = Clock::now();
                                       std::lock_guard<std::mutex> l(m_);
                                       prev_setpoint_ = setpoint_;
                                       prev_setpoint_seq_ = setpoint_seq_;
                                       setpoint_ = s.pose();
                                       setpoint_seq_ = s.header().source_seq();
                                       setpoint_at_ = now;
                                       path_.push_back({s.pose(), now});
                                       if (path_.size() > kPathPoints) path_.pop_front();
                                     })) {}

void Observer::onPath(const msg::PlatformPose& truth) {
  // The nearest point of the polyline of received setpoints (translation; the angle to the
  // nearer end of that segment). Caller holds m_.
  if (path_.empty()) return;
  double best = INFINITY, best_urad = 0, best_lag_s = 0;
  const auto newest = path_.back().at;
  const auto at = [](const msg::PlatformPose& p, int i) { return p.position_m()[i]; };
  for (std::size_t k = 0; k < path_.size(); ++k) {
    const PathPoint& a = path_[k];
    const PathPoint& b = path_[k + 1 < path_.size() ? k + 1 : k];
    double dd = 0, dx = 0;
    for (int i = 0; i < 3; ++i) {
      const double d = at(b.pose, i) - at(a.pose, i);
      dd += d * d;
      dx += (at(truth, i) - at(a.pose, i)) * d;
    }
    const double u = dd > 0 ? std::clamp(dx / dd, 0.0, 1.0) : 0.0;
    double e = 0;
    for (int i = 0; i < 3; ++i) {
      const double q = at(a.pose, i) + u * (at(b.pose, i) - at(a.pose, i));
      e += std::pow(at(truth, i) - q, 2);
    }
    if (e < best) {
      best = e;
      best_urad = angleUrad(truth, u < 0.5 ? a.pose : b.pose);
      best_lag_s = std::chrono::duration<double>(newest - a.at).count() -
                   u * std::chrono::duration<double>(b.at - a.at).count();
    }
  }
  w_.path_um = std::max(w_.path_um, std::sqrt(best) * 1e6);
  w_.path_urad = std::max(w_.path_urad, best_urad);
  w_.lag_ms = std::max(w_.lag_ms, 1e3 * best_lag_s);
}

std::optional<msg::PlatformPose> Observer::planned(Clock::time_point now) const {
  if (!setpoint_) return std::nullopt;
  msg::PlatformPose p = *setpoint_;
  if (!prev_setpoint_ || setpoint_seq_ <= prev_setpoint_seq_) return p;
  const double dt_s = 1e-3 * static_cast<double>(setpoint_seq_ - prev_setpoint_seq_);
  const double ahead_s = std::chrono::duration<double>(now - setpoint_at_).count();
  for (int i = 0; i < 3; ++i)
    p.position_m()[i] +=
        (setpoint_->position_m()[i] - prev_setpoint_->position_m()[i]) / dt_s * ahead_s;
  return p;
}

void Observer::baselineStart() {
  std::lock_guard<std::mutex> l(m_);
  w_ = {};
  mode_ = Mode::Baseline;
}

Window Observer::baselineEnd() {
  std::lock_guard<std::mutex> l(m_);
  mode_ = Mode::Off;
  return w_;
}

void Observer::arm(Clock::time_point t) {
  std::lock_guard<std::mutex> l(m_);
  w_ = {};
  t0_ = t;
  ref_.reset();
  mode_ = Mode::Moving;
}

void Observer::armHold(Clock::time_point t) {
  std::lock_guard<std::mutex> l(m_);
  w_ = {};
  t0_ = t;
  ref_ = truth_;
  mode_ = Mode::Holding;
}

bool Observer::braked() const {
  std::lock_guard<std::mutex> l(m_);
  return w_.braked;
}

Clock::time_point Observer::brakeStart() const {
  std::lock_guard<std::mutex> l(m_);
  return brake_at_;
}

Window Observer::disarm() {
  std::lock_guard<std::mutex> l(m_);
  mode_ = Mode::Off;
  return w_;
}

void Observer::onDrive(const msg::SimActuatorDrive& d) {
  const auto now = Clock::now();
  std::lock_guard<std::mutex> l(m_);
  if (mode_ == Mode::Baseline && d.brake()) ++w_.brake_drives;  // the loop was not free
  if (mode_ != Mode::Moving && mode_ != Mode::Holding) return;
  if (d.brake()) ++w_.brake_drives;
  if (!w_.braked && d.brake()) {
    // A run of braked drives begins: measured from here (the one that latches is the last).
    w_.braked = true;
    brake_at_ = now;
    w_.detect_ms = std::max(0.0, std::chrono::duration<double, std::milli>(now - t0_).count());
    // The setpoint stream's first missing sample: one 1 ms period after the last arrival.
    w_.missing_ms =
        std::max(0.0, std::chrono::duration<double, std::milli>(now - setpoint_at_).count() - 1.0);
    if (mode_ == Mode::Moving && truth_) {  // from here on: hold where it is
      ref_ = truth_;
      w_.post_um = w_.post_urad = 0;
    }
  } else if (w_.braked && !d.brake() && mode_ == Mode::Moving) {
    // FORCE again: that was a short hold (a stale input that came back), not the safe state.
    w_.braked = false;
    ++w_.holds;
  }
  if (w_.braked) w_.hold_s = std::chrono::duration<double>(now - brake_at_).count();
}

void Observer::onTruth(const msg::SimTruth& t) {
  std::lock_guard<std::mutex> l(m_);
  truth_ = t.pose();
  if (mode_ == Mode::Baseline || mode_ == Mode::Moving) onPath(t.pose());
  if (mode_ == Mode::Moving) {
    if (const auto plan = planned(Clock::now())) {
      w_.track_um = std::max(w_.track_um, distanceUm(t.pose(), *plan));
      w_.track_urad = std::max(w_.track_urad, angleUrad(t.pose(), *plan));
    }
  }
  if (mode_ == Mode::Baseline || (mode_ == Mode::Moving && !w_.braked)) {
    const auto plan = planned(Clock::now());
    if (!plan) return;
    w_.pre_um = std::max(w_.pre_um, distanceUm(t.pose(), *plan));
    w_.pre_urad = std::max(w_.pre_urad, angleUrad(t.pose(), *plan));
  } else if ((mode_ == Mode::Moving || mode_ == Mode::Holding) && ref_) {
    w_.post_um = std::max(w_.post_um, distanceUm(t.pose(), *ref_));
    w_.post_urad = std::max(w_.post_urad, angleUrad(t.pose(), *ref_));
  }
}

LogCheck checkRecording(const std::string& exe, const std::string& dir, const std::string& needle) {
  LogCheck c;
  // The text form: --json counts the events but does not list their messages.
  const auto [rc, info] = capture(fmt::format("'{}' info '{}' --events 2>&1", exe, dir));
  if (rc != 0) {
    c.what = fmt::format("hexapod-log info exited {}", rc);
    return c;
  }
  if (needle.empty()) {
    c.ok = true;
    c.what = "readable (hexapod-log info: exit 0)";
    return c;
  }
  if (needle != "STATE_FAULT") {
    c.ok = info.find(needle) != std::string::npos;
    c.what = c.ok ? "'" + needle + "' in the recording's events (hexapod-log info --events)"
                  : "'" + needle + "' not in the recording's events";
    return c;
  }
  const auto [rc2, out] = capture(fmt::format(
      "'{}' export '{}' --topic 'hexapod/Health/*' --format jsonl --fields service,state,text "
      "--no-units 2>&1",
      exe, dir));
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find("STATE_FAULT") == std::string::npos ||
        line.find("\"recorder\"") != std::string::npos)
      continue;
    c.ok = true;
    const auto j = nlohmann::json::parse(line, nullptr, false);
    c.what = "Health FAULT recorded: " + (j.is_object() ? j.value("service", std::string()) + ": " +
                                                              j.value("text", std::string())
                                                        : line.substr(0, 120));
    return c;
  }
  c.what =
      fmt::format("no loop service's STATE_FAULT in the recorded Health (export exit {})", rc2);
  return c;
}

}  // namespace hexapod::faultprobe
