#include "hexapod/control/sensor_cross_check.hpp"

#include "hexapod/kinematics/inverse.hpp"

#include <Eigen/LU>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace hexapod::control {

namespace {
void positive(double v, const char* name) {
  if (!(v > 0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("CrossCheckParams.") + name +
                                " must be finite and > 0");
}
void nonNegative(double v, const char* name) {
  if (!(v >= 0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("CrossCheckParams.") + name +
                                " must be finite and >= 0");
}
void count(int v, int lo, int hi, const char* name) {
  if (v < lo || v > hi)
    throw std::invalid_argument(std::string("CrossCheckParams.") + name + " must be within " +
                                std::to_string(lo) + ".." + std::to_string(hi));
}
template <std::size_t N, class... A>
void format(char (&buf)[N], fmt::format_string<A...> f, A&&... a) {
  const auto r = fmt::format_to_n(buf, N - 1, f, std::forward<A>(a)...);
  *r.out = '\0';
}
}  // namespace

void validate(const CrossCheckParams& p) {
  for (int n = 0; n < 6; ++n)
    if (!p.actuators.base[n].allFinite() || !p.actuators.platform[n].allFinite() ||
        !p.sensors.base[n].allFinite() || !p.sensors.platform[n].allFinite())
      throw std::invalid_argument("CrossCheckParams: joint of leg " + std::to_string(n + 1) +
                                  " not finite");
  positive(p.sample_period, "sample_period (s)");
  positive(p.stiffness, "stiffness (N/m)");
  nonNegative(p.reflected_mass, "reflected_mass (kg)");
  nonNegative(p.viscous_friction, "viscous_friction (N s/m)");
  nonNegative(p.damping, "damping (N s/m)");
  positive(p.force_step, "force_step (N)");
  nonNegative(p.coulomb_friction, "coulomb_friction (N)");
  positive(p.coulomb_velocity, "coulomb_velocity (m/s)");
  nonNegative(p.force_error, "force_error (N)");
  nonNegative(p.force_bias, "force_bias (N)");
  nonNegative(p.force_rms, "force_rms (N)");
  if (!(p.stiffness_tolerance >= 0 && p.stiffness_tolerance < 1))
    throw std::invalid_argument("CrossCheckParams.stiffness_tolerance must be within 0..1");
  nonNegative(p.encoder_resolution, "encoder_resolution (m)");
  nonNegative(p.sensor_resolution, "sensor_resolution (m)");
  nonNegative(p.sensor_noise, "sensor_noise (m)");
  nonNegative(p.instant_sigmas, "instant_sigmas");
  if (!(p.margin >= 1) || !std::isfinite(p.margin))
    throw std::invalid_argument("CrossCheckParams.margin must be finite and >= 1");
  positive(p.min_threshold, "min_threshold (m)");
  count(p.rms_window, 4, kCrossCheckMaxWindow, "rms_window (samples)");
  count(p.bias_window, 1, kCrossCheckMaxWindow, "bias_window (samples)");
  positive(p.baseline_time, "baseline_time (s)");
  count(p.learn_samples, 1, 100000, "learn_samples");
  positive(p.max_baseline, "max_baseline (m)");
  count(p.settle_samples, 0, 100000, "settle_samples");
  count(p.clear_samples, 1, 100000, "clear_samples");
  count(p.feedback_timeout, 1, 100000, "feedback_timeout (samples)");
}

const char* toString(CrossCheckState s) noexcept {
  switch (s) {
    case CrossCheckState::Off:
      return "off";
    case CrossCheckState::Waiting:
      return "waiting";
    case CrossCheckState::Settling:
      return "settling";
    case CrossCheckState::Learning:
      return "learning";
    case CrossCheckState::Armed:
      return "armed";
  }
  return "?";
}

const char* toString(CrossCheckTest t) noexcept {
  switch (t) {
    case CrossCheckTest::None:
      return "none";
    case CrossCheckTest::Instant:
      return "instant";
    case CrossCheckTest::Rms:
      return "rms";
    case CrossCheckTest::Bias:
      return "bias";
    case CrossCheckTest::Calibration:
      return "start-up offset";
  }
  return "?";
}

SensorCrossCheck::SensorCrossCheck(const CrossCheckParams& p) : p_((validate(p), p)) {}

void SensorCrossCheck::addPose(std::uint64_t seq, const Pose& pose) noexcept {
  Kept& k = poses_[static_cast<std::size_t>(seq % kPoses)];
  k.seq = seq;
  k.pose = pose;
}

void SensorCrossCheck::tick() noexcept {
  if (since_match_ < p_.feedback_timeout) ++since_match_;
  if (since_match_ >= p_.feedback_timeout && out_.state != CrossCheckState::Off) {
    // The verdict is kept: a channel refused before the feedback stopped stays refused.
    out_.state = CrossCheckState::Off;
    have_last_ = false;
    if (!out_.tripped) format(out_.text, "cross-check off: no actuator feedback");
  }
}

void SensorCrossCheck::setState(CrossCheckState s) {
  if (s == out_.state) return;
  out_.state = s;
  phase_count_ = 0;
  if (out_.tripped) return;  // the text names the channel until it clears
  switch (s) {
    case CrossCheckState::Off:
      format(out_.text, "cross-check off: no actuator feedback");
      break;
    case CrossCheckState::Waiting:
      format(out_.text, "cross-check waiting: braked since start (spring forces unknown)");
      break;
    case CrossCheckState::Settling:
      format(out_.text, "cross-check settling after the brake release");
      break;
    case CrossCheckState::Learning:
      format(out_.text, "cross-check learning the sensors' offsets");
      break;
    case CrossCheckState::Armed:
      format(out_.text, "cross-check armed");
      break;
  }
}

void SensorCrossCheck::trip(int channel, CrossCheckTest t, double figure, double threshold) {
  quiet_ = 0;
  if (out_.tripped && out_.channel == channel + 1) return;
  out_.tripped = true;
  out_.channel = channel + 1;
  out_.test = t;
  out_.figure = figure;
  out_.threshold = threshold;
  format(out_.text, "sensor {}: cross-check {:.3g} um > {:.3g} um ({})", channel + 1, 1e6 * figure,
         1e6 * threshold, toString(t));
}

void SensorCrossCheck::resetWindows() {
  window_fill_ = 0;
  window_next_ = 0;
}

const CrossCheckResult& SensorCrossCheck::onFeedback(const DriveSample& fb) noexcept {
  if (fb.seq == 0 || (have_last_ && fb.seq <= last_seq_)) return out_;  // unknown or repeated
  const Kept& k = poses_[static_cast<std::size_t>(fb.seq % kPoses)];
  if (k.seq != fb.seq || !fb.motor_position.allFinite() || !fb.force.allFinite()) {
    ++out_.unmatched;
    return out_;
  }
  since_match_ = 0;
  check(k.pose, fb);
  return out_;
}

void SensorCrossCheck::check(const Pose& pose, const DriveSample& fb) {
  const double k = p_.stiffness;
  const Vector6d xprev = last_xm_, fprev = last_force_, vprev = last_vm_;
  const std::uint64_t sprev = last_seq_;
  const bool aligned = have_last_ && fb.seq == sprev + 1 && poses_[sprev % kPoses].seq == sprev;
  const Pose pose_prev = aligned ? poses_[sprev % kPoses].pose : pose;
  if (ring_next_ > 0) {
    ring_hold_ = std::max(ring_hold_, ring_next_);
    ring_next_ = 0;
  }
  // Motor velocity and acceleration from the positions (a skipped feedback spans more steps).
  Vector6d vm = Vector6d::Zero(), am = Vector6d::Zero();
  step_.setZero();
  const bool continued = have_last_;
  if (continued) {
    const double dt = static_cast<double>(fb.seq - last_seq_) * p_.sample_period;
    vm = (fb.motor_position - last_xm_) / dt;
    am = (vm - last_vm_) / dt;
    // A step of the drive force beyond any the loop makes (an amplifier fault: actuator
    // health's) rings the motor mode (318 Hz at the plant's figures), which the 1 kHz positions
    // cannot follow: no new trip until it has rung down (five decay times of 2 m / c).
    step_ = (fb.force - last_force_).cwiseAbs();
    if (step_.maxCoeff() > p_.force_step) {
      const double decay = p_.damping > 0 ? 2 * p_.reflected_mass / p_.damping : 0.0;
      // The step is in sample k; an aligned check is of sample k - 1: it rings from the next.
      (aligned ? ring_next_ : ring_hold_) =
          static_cast<int>(std::ceil(5 * decay / p_.sample_period));
    }
  }
  last_force_ = fb.force;
  // A release (or feedback again after an outage) settles first: the drive force steps.
  const bool released = !fb.brake && (was_braked_ || !continued);
  last_seq_ = fb.seq;
  last_xm_ = fb.motor_position;
  last_vm_ = vm;
  have_last_ = true;
  was_braked_ = fb.brake;

  // Actuator-space difference, mapped to sensor space: r_s = J_s J_a^-1 d_a.
  const Matrix6d Ja = lengthJacobian(p_.actuators, pose_prev);
  const Matrix6d Js = lengthJacobian(p_.sensors, pose_prev);
  const Eigen::PartialPivLU<Matrix6d> lu(Ja);
  const Matrix6d Ja_inv = lu.inverse();
  const Matrix6d M = Js * Ja_inv;

  // Spring force: the drive force less the modelled friction and motor inertia. Under the
  // brake the drive force acts on nothing and the payload settles on the springs to its static
  // load, which is not the force of the last samples before the brake: those carry the
  // payload's inertia (a brake while a move accelerates: ~100 N a leg, ~1 um in sensor space,
  // which kept a cleared channel from ever agreeing again). The static load is the baseline
  // wrench (learned at rest, followed while healthy) carried to the pose: J_a^T f is the wrench
  // about the platform origin, which gravity's does not change with a translation (a rotation
  // delta turns the centre of mass: an error of about delta times the payload's moment).
  Vector6d spring;
  if (!fb.brake) {
    for (int n = 0; n < 6; ++n) {
      const double f = aligned ? fprev(n) : fb.force(n);
      const double v = aligned ? 0.5 * (vm(n) + vprev(n)) : vm(n);
      spring(n) = f - p_.viscous_friction * v -
                  p_.coulomb_friction * std::tanh(v / p_.coulomb_velocity) -
                  p_.reflected_mass * am(n);
    }
    if (released) {
      resetWindows();
      setState(CrossCheckState::Settling);
    }
  } else {
    if (!learned_) {
      setState(CrossCheckState::Waiting);
      return;
    }
    spring = Ja_inv.transpose() * static_wrench_;
    setState(CrossCheckState::Armed);
  }
  const Vector6d predicted = (aligned ? xprev : fb.motor_position) - spring / k;
  const Vector6d expected = legLengths(p_.actuators, pose_prev);
  const Vector6d r = M * (predicted - expected);
  if (!r.allFinite()) return;

  if (out_.state == CrossCheckState::Settling) {
    if (++phase_count_ > p_.settle_samples)
      setState(learned_ ? CrossCheckState::Armed : CrossCheckState::Learning);
    if (out_.state == CrossCheckState::Settling) return;
  }
  if (out_.state == CrossCheckState::Learning) {
    if (phase_count_ == 0) {
      sum_.setZero();
      force_baseline_.setZero();
      static_wrench_.setZero();
    }
    sum_ += r;
    force_baseline_ += spring;
    static_wrench_ += Ja.transpose() * spring;
    if (++phase_count_ < p_.learn_samples) return;
    out_.baseline = sum_ / p_.learn_samples;
    force_baseline_ /= p_.learn_samples;
    static_wrench_ /= p_.learn_samples;
    learned_ = true;
    int worst = 0;
    out_.baseline.cwiseAbs().maxCoeff(&worst);
    setState(CrossCheckState::Armed);
    if (std::abs(out_.baseline(worst)) > p_.max_baseline)
      trip(worst, CrossCheckTest::Calibration, std::abs(out_.baseline(worst)), p_.max_baseline);
    return;
  }
  ++out_.checked;

  // Thresholds from the error bounds, per channel (docs/faults.md).
  const double qe = p_.encoder_resolution, qs = p_.sensor_resolution, sn = p_.sensor_noise;
  Vector6d ea, eb, var;  // per actuator, m (var: m^2): every sample / slowly varying / rms
  for (int n = 0; n < 6; ++n) {
    const double stiff = p_.stiffness_tolerance * std::abs(spring(n) - force_baseline_(n)) / k;
    ea(n) = 0.5 * qe + p_.force_error / k + stiff;
    eb(n) = p_.force_bias / k + stiff;
    var(n) = qe * qe / 12 + (p_.force_rms / k) * (p_.force_rms / k);
  }
  const Matrix6d Mabs = M.cwiseAbs();
  const Vector6d ti =
      (p_.margin * (Mabs * ea + Vector6d::Constant(0.5 * qs + p_.instant_sigmas * sn)))
          .cwiseMax(p_.min_threshold);
  const Vector6d sd =
      (M.cwiseAbs2() * var + Vector6d::Constant(sn * sn + qs * qs / 12)).cwiseSqrt();
  // The loop's own force steps ring the motor mode too (a 300 N step: ~0.7 um for a few
  // samples); nominal, planned motion steps by tens of N. No allowance is made for them: a
  // noisy channel makes the law's forces jitter, and an allowance from that jitter hides the
  // noise and lets the ring name another channel. So a setpoint step (the planner never makes
  // one) can trip the rms test: docs/faults.md.
  const Vector6d tb = p_.margin * (Mabs * eb + Vector6d::Constant(0.5 * qs) +
                                   3.0 * sd / std::sqrt(static_cast<double>(p_.bias_window)));

  const Vector6d d = r - out_.baseline;
  const int wmax = std::max(p_.rms_window, p_.bias_window);
  const bool ringing = ring_hold_ > 0;
  if (ringing) {
    --ring_hold_;
    ++out_.transients;
    resetWindows();  // the ring must not enter the windows
  } else {
    window_[static_cast<std::size_t>(window_next_)] = d;
    window_next_ = (window_next_ + 1) % wmax;
    window_fill_ = std::min(window_fill_ + 1, wmax);
  }
  auto windowMean = [&](const std::array<Vector6d, kCrossCheckMaxWindow>& w, int len, bool square) {
    Vector6d s = Vector6d::Zero();
    for (int i = 0; i < len; ++i) {
      const Vector6d& v = w[static_cast<std::size_t>((window_next_ - 1 - i + wmax) % wmax)];
      s += square ? Vector6d(v.cwiseAbs2()) : v;
    }
    return Vector6d(s / len);
  };
  out_.residual = d;
  out_.instant = ti;
  out_.rms_threshold =
      (p_.margin * sd).cwiseMax(p_.min_threshold / std::max(1.0, p_.instant_sigmas));
  out_.bias_threshold = tb;
  out_.ratio = {0, 0, 0};

  // The tests. A trip names the channel with the largest sum of figure / threshold over the
  // tests, not the one test's largest: a noisy channel makes the law's forces jitter, whose
  // ring may peak on another channel in one sample, but the noisy one leads the sum.
  bool over = false, quiet = true;
  Vector6d score = Vector6d::Zero(), best = Vector6d::Zero();
  std::array<CrossCheckTest, 6> best_test{};
  Vector6d best_figure = Vector6d::Zero(), best_threshold = Vector6d::Zero();
  auto consider = [&](const Vector6d& f, const Vector6d& t, CrossCheckTest kind) {
    auto& ratio = out_.ratio[static_cast<std::size_t>(kind) - 1];
    for (int n = 0; n < 6; ++n) {
      const double q = f(n) / t(n);
      ratio = std::max(ratio, q);
      if (q > 0.5) quiet = false;
      if (q > 1) over = true;
      score(n) += q;
      if (q > best(n)) {
        best(n) = q;
        best_test[static_cast<std::size_t>(n)] = kind;
        best_figure(n) = f(n);
        best_threshold(n) = t(n);
      }
    }
  };
  consider(d.cwiseAbs(), ti, CrossCheckTest::Instant);
  if (window_fill_ >= p_.rms_window) {
    // About the window's mean: the noise alone (a bias is the bias test's, with its own bound).
    const Vector6d mean = windowMean(window_, p_.rms_window, false);
    const Vector6d v = windowMean(window_, p_.rms_window, true) - mean.cwiseAbs2();
    const Vector6d tr =
        (p_.margin * sd).cwiseMax(p_.min_threshold / std::max(1.0, p_.instant_sigmas));
    out_.rms_threshold = tr;
    consider(v.cwiseMax(0.0).cwiseSqrt(), tr, CrossCheckTest::Rms);
  }
  if (window_fill_ >= p_.bias_window)
    consider(windowMean(window_, p_.bias_window, false).cwiseAbs(), tb, CrossCheckTest::Bias);

  const bool holding = fb.brake || ringing;
  out_.holding = holding;
  // Two samples in a row over: one sample's ring is not a fault, and the second sample names
  // the channel (by the sum of both scores) once the noisy or jumped channel leads. The first
  // must be clean (not ringing): the second may ring, since a sensor fault makes the law's
  // forces step too and must not hide behind that.
  if (over && pending_ && !fb.brake) {
    int channel = 0;
    (score + pending_score_).maxCoeff(&channel);
    trip(channel, best_test[static_cast<std::size_t>(channel)], best_figure(channel),
         best_threshold(channel));
  }
  pending_ = over && !holding;
  if (pending_) pending_score_ = score;
  if (fb.brake) {
    // Under the brake only whether a tripped channel agrees again: the payload rings on the
    // springs there (lightly damped), which the rms test would take for noise.
    quiet = out_.ratio[0] <= 0.5 && out_.ratio[2] <= 0.5;
  }
  if (quiet && !ringing) {
    // A start-up offset is never cleared here: the baseline itself is wrong (the service restarts).
    if (out_.tripped && out_.test != CrossCheckTest::Calibration && ++quiet_ >= p_.clear_samples) {
      out_.tripped = false;
      out_.channel = 0;
      out_.test = CrossCheckTest::None;
      format(out_.text, "cross-check armed (the channel agrees again)");
    }
    // Slow changes that are not faults (temperature, elevation: the stiffness error under a
    // changed force) follow into the baseline, only while every channel is well within.
    if (!out_.tripped && !fb.brake) {
      const double a = p_.sample_period / p_.baseline_time;
      out_.baseline += a * d;
      force_baseline_ += a * (spring - force_baseline_);
      static_wrench_ += a * (Ja.transpose() * spring - static_wrench_);
    }
  } else {
    quiet_ = 0;
  }
}

}  // namespace hexapod::control
