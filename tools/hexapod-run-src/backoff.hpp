#pragma once
// hexapod-run --site's restart policy (no processes here, so tests/unit/run tests it): a
// service that exits is restarted after a delay that starts at `initial_s` and doubles with
// every exit up to `max_s`; a run that lasted `reset_after_s` or longer counts as healthy and
// the next delay starts again at `initial_s`. A service that crashes at once therefore costs
// a restart every 30 s, not a busy loop, and one that ran for days restarts at once.
namespace hexapod::run {

struct BackoffPolicy {
  double initial_s = 0.5;
  double max_s = 30;
  double reset_after_s = 60;
};

class Backoff {
 public:
  explicit Backoff(BackoffPolicy p = {}) : p_(p) {}
  /// The service exited after running `uptime_s`: the delay before its restart, s.
  double onExit(double uptime_s) {
    if (uptime_s >= p_.reset_after_s) next_s_ = p_.initial_s;
    const double d = next_s_;
    next_s_ = next_s_ * 2 > p_.max_s ? p_.max_s : next_s_ * 2;
    ++restarts_;
    return d;
  }
  int restarts() const { return restarts_; }

 private:
  BackoffPolicy p_;
  double next_s_ = p_.initial_s;
  int restarts_ = 0;
};

}  // namespace hexapod::run
