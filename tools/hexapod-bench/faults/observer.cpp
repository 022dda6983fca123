#include "observer.hpp"

#include <algorithm>
#include <chrono>

namespace hexapod::bench::faults {

std::uint64_t steadyNs() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::steady_clock::now().time_since_epoch())
                                        .count());
}

namespace {
template <class P>
PoseRec poseRec(std::uint64_t seq, const P& pose) {
  PoseRec r;
  r.seq = seq;
  r.recv_ns = steadyNs();
  r.position = {pose.position_m()[0], pose.position_m()[1], pose.position_m()[2]};
  r.rotation = Eigen::Quaterniond(pose.quaternion()[0], pose.quaternion()[1], pose.quaternion()[2],
                                  pose.quaternion()[3]);
  return r;
}
}  // namespace

struct Observer::Impl {
  dds::Node& node;
  mutable std::mutex m;
  Series s;
  std::uint64_t last_truth = 0, last_setpoint = 0, fault_seq = 0;
  bool in_motion = false;
  std::unique_ptr<dds::Reader<msg::SimTruth>> r_truth;
  std::unique_ptr<dds::Reader<msg::Setpoint>> r_setpoint;
  std::unique_ptr<dds::Reader<msg::PlatformState>> r_state;
  std::unique_ptr<dds::Reader<msg::SimActuatorStatus>> r_status;
  std::unique_ptr<dds::Reader<msg::SimActuatorDrive>> r_drive;
  std::unique_ptr<dds::Reader<msg::ActuatorCommand>> r_command;
  std::unique_ptr<dds::Writer<msg::SimFault>> w_fault;

  explicit Impl(dds::Node& n) : node(n) {
    namespace topic = dds::topic;
    namespace qos = dds::qos;
    r_truth =
        node.reader<msg::SimTruth>(topic::kSimTruth, qos::kMonitor,
                                   [this](const msg::SimTruth& t, const dds::fdds::SampleInfo&) {
                                     PoseRec r = poseRec(t.header().source_seq(), t.pose());
                                     r.sensor_length = t.sensor_lengths_m();
                                     for (unsigned n = 0; n < 6; ++n) {
                                       if (t.sensor_fault()[n] != 0) r.sensor_fault |= 1u << n;
                                       if (t.actuator_fault()[n] != 0) r.actuator_fault |= 1u << n;
                                     }
                                     std::lock_guard<std::mutex> l(m);
                                     s.truth.push_back(r);
                                     last_truth = std::max(last_truth, r.seq);
                                   });
    r_setpoint =
        node.reader<msg::Setpoint>(topic::kSetpoint, qos::kMonitor,
                                   [this](const msg::Setpoint& p, const dds::fdds::SampleInfo&) {
                                     PoseRec r = poseRec(p.header().source_seq(), p.pose());
                                     r.enable = p.enable();
                                     r.in_motion = p.in_motion();
                                     std::lock_guard<std::mutex> l(m);
                                     s.setpoint.push_back(r);
                                     last_setpoint = std::max(last_setpoint, r.seq);
                                     in_motion = r.in_motion;
                                   });
    r_state = node.reader<msg::PlatformState>(
        topic::kPlatformState, qos::kMonitor,
        [this](const msg::PlatformState& p, const dds::fdds::SampleInfo&) {
          const CheckRec r{p.header().source_seq(), p.check_threshold_m()};
          std::lock_guard<std::mutex> l(m);
          s.check.push_back(r);
        });
    r_status = node.reader<msg::SimActuatorStatus>(
        topic::kSimActuatorStatus, qos::kMonitor,
        [this](const msg::SimActuatorStatus& a, const dds::fdds::SampleInfo&) {
          const BrakeRec r{a.header().source_seq(), steadyNs(), a.brake_engaged(), a.force_n()};
          std::lock_guard<std::mutex> l(m);
          s.status.push_back(r);
        });
    r_drive = node.reader<msg::SimActuatorDrive>(
        topic::kSimActuatorDrive, qos::kMonitor,
        [this](const msg::SimActuatorDrive& d, const dds::fdds::SampleInfo&) {
          const BrakeRec r{d.header().source_seq(), steadyNs(), d.brake(), d.force_n()};
          std::lock_guard<std::mutex> l(m);
          s.drive.push_back(r);
        });
    r_command = node.reader<msg::ActuatorCommand>(
        topic::kActuatorCommand, qos::kMonitor,
        [this](const msg::ActuatorCommand& c, const dds::fdds::SampleInfo&) {
          const CommandRec r{c.header().source_seq(), steadyNs(), c.mode() == msg::ACTUATOR_FORCE,
                             c.state(), c.fault_code()};
          std::lock_guard<std::mutex> l(m);
          s.command.push_back(r);
        });
    w_fault = node.writer<msg::SimFault>(topic::kSimFault, qos::kCommand);
  }
};

Observer::Observer(dds::Node& node) : impl_(std::make_unique<Impl>(node)) {}
Observer::~Observer() = default;

void Observer::clear() {
  std::lock_guard<std::mutex> l(impl_->m);
  impl_->s = Series{};
}

Series Observer::snapshot() const {
  std::lock_guard<std::mutex> l(impl_->m);
  return impl_->s;
}

std::uint64_t Observer::lastTruthSeq() const {
  std::lock_guard<std::mutex> l(impl_->m);
  return impl_->last_truth;
}

std::uint64_t Observer::lastSetpointSeq() const {
  std::lock_guard<std::mutex> l(impl_->m);
  return impl_->last_setpoint;
}

bool Observer::lastSetpointInMotion() const {
  std::lock_guard<std::mutex> l(impl_->m);
  return impl_->in_motion;
}

std::uint64_t Observer::inject(msg::SimFaultKind kind, unsigned channel, double value) {
  msg::SimFault f;
  std::uint64_t id = 0;
  {
    std::lock_guard<std::mutex> l(impl_->m);
    id = ++impl_->fault_seq;
  }
  f.header().source_seq(id);
  f.header().publish_time_ns(dds::wallNs());
  f.command_id(id);
  f.kind(kind);
  f.channel(channel);
  f.value(value);
  impl_->w_fault->write(f);
  return id;
}

}  // namespace hexapod::bench::faults
