#include "fuzz.hpp"

#include "system.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <thread>

namespace hexapod::bench::faults {

namespace {

class Garbage {
 public:
  double value(double plausible) {
    switch (pick_(rng_) % 6) {
      case 0:
        return std::numeric_limits<double>::quiet_NaN();
      case 1:
        return (rng_() & 1) ? std::numeric_limits<double>::infinity()
                            : -std::numeric_limits<double>::infinity();
      case 2:
        return (rng_() & 1) ? 1e30 : -1e30;
      case 3:
        return uniform_(rng_) * 1e3;
      case 4:
        return plausible + 1e-3;  // looks right, is 1 mm off
      default:
        return uniform_(rng_);
    }
  }
  std::uint64_t seq(std::uint64_t now) {
    switch (pick_(rng_) % 4) {
      case 0:
        return now > 1000 ? now - 1000 : 0;  // old
      case 1:
        return now + 1'000'000;  // the future
      case 2:
        return now + 1;
      default:
        return now;
    }
  }
  template <class P>
  void pose(P& p, const Eigen::Vector3d& at) {
    p.position_m({value(at.x()), value(at.y()), value(at.z())});
    p.quaternion({value(1), value(0), value(0), value(0)});
  }

 private:
  std::mt19937_64 rng_{13};
  std::uniform_int_distribution<int> pick_{0, 1 << 20};
  std::uniform_real_distribution<double> uniform_{-1, 1};
};

}  // namespace

FuzzCounts fuzzLoopTopics(FaultSystem& sys, double seconds) {
  auto& node = sys.node();
  auto w_set = node.writer<msg::Setpoint>(dds::topic::kSetpoint, dds::qos::kLoop);
  auto w_state = node.writer<msg::PlatformState>(dds::topic::kPlatformState, dds::qos::kLoop);
  auto w_cmd = node.writer<msg::ActuatorCommand>(dds::topic::kActuatorCommand, dds::qos::kLoop);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // matched with the services
  Garbage g;
  FuzzCounts n;
  const Eigen::Vector3d at = [&] {
    const auto s = sys.monitor().setpoint();
    return s ? Eigen::Vector3d(s->pose().position_m()[0], s->pose().position_m()[1],
                               s->pose().position_m()[2])
             : Eigen::Vector3d::Zero();
  }();
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    const std::uint64_t now = sys.observer().lastTruthSeq();
    msg::Setpoint sp;
    sp.header().source_seq(g.seq(now));
    sp.header().source_time_ns(dds::wallNs());
    sp.enable(true);
    g.pose(sp.pose(), at);
    for (int i = 0; i < 6; ++i) {
      sp.sensor_lengths_m()[i] = g.value(1.5);
      sp.sensor_velocity_mps()[i] = g.value(0);
    }
    sp.in_motion(true);
    sp.move_id(kFuzzMoveId);
    if (w_set->write(sp)) ++n.setpoint;
    msg::PlatformState ps;
    ps.header().source_seq(g.seq(now));
    ps.header().source_time_ns(dds::wallNs());
    g.pose(ps.pose(), at);
    ps.valid(true);
    ps.source(msg::ESTIMATE_TRACKED);
    ps.residual_m(g.value(0));
    ps.condition(g.value(10));
    for (int i = 0; i < 6; ++i) ps.sensor_lengths_m()[i] = g.value(1.5);
    if (w_state->write(ps)) ++n.state;
    msg::ActuatorCommand ac;
    ac.header().source_seq(g.seq(now));
    ac.header().source_time_ns(dds::wallNs());
    ac.mode(msg::ACTUATOR_FORCE);
    for (int i = 0; i < 6; ++i) ac.force_n()[i] = g.value(1e4);
    ac.state(1);
    if (w_cmd->write(ac)) ++n.command;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return n;
}

}  // namespace hexapod::bench::faults
