#pragma once
// The wall-clock offset a service sees against its peers' Health heartbeats (issue 14 item 5,
// docs/deployment.md "Clocks"). At arrival: observed = wall_now - peer's publish_time_ns =
// (this host's clock - the peer's) + transport latency; the two cannot be told apart from
// one-way messages, so the figure is a bound of offset + latency, reported as such. Per peer
// the smallest |observed| of the last `window` heartbeats is kept (the latency is >= 0 and
// its spikes are what the minimum filters out); the worst peer is reported. Staleness is never
// judged from this: it stays on the receiver's monotonic clock at arrival. Plain C++, no DDS.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <string>

namespace hexapod::dds {

class ClockOffsets {
 public:
  struct Worst {
    std::string peer;     ///< empty: no peer heard
    double offset_s = 0;  ///< signed: > 0 this host's clock ahead (or latency)
    bool warning = false;
  };

  explicit ClockOffsets(double warn_s, std::size_t window = 10)
      : warn_s_(warn_s), window_(window) {}

  /// A heartbeat of `peer` stamped `peer_stamp_ns` (its wall clock) arrived at `wall_now_ns`.
  void onHeartbeat(const std::string& peer, std::uint64_t peer_stamp_ns,
                   std::uint64_t wall_now_ns) {
    const double s =
        static_cast<double>(static_cast<std::int64_t>(wall_now_ns - peer_stamp_ns)) * 1e-9;
    std::lock_guard<std::mutex> l(m_);
    auto& q = peers_[peer];
    q.push_back(s);
    while (q.size() > window_) q.pop_front();
  }
  /// Forgets a peer (it stopped): its old figures must not keep a warning up.
  void forget(const std::string& peer) {
    std::lock_guard<std::mutex> l(m_);
    peers_.erase(peer);
  }

  Worst worst() const {
    std::lock_guard<std::mutex> l(m_);
    Worst w;
    for (const auto& [peer, q] : peers_) {
      if (q.empty()) continue;
      const double best = *std::min_element(
          q.begin(), q.end(), [](double a, double b) { return std::fabs(a) < std::fabs(b); });
      if (w.peer.empty() || std::fabs(best) > std::fabs(w.offset_s)) {
        w.peer = peer;
        w.offset_s = best;
      }
    }
    w.warning = !w.peer.empty() && std::fabs(w.offset_s) > warn_s_;
    return w;
  }

 private:
  double warn_s_;
  std::size_t window_;
  mutable std::mutex m_;
  std::map<std::string, std::deque<double>> peers_;
};

}  // namespace hexapod::dds
