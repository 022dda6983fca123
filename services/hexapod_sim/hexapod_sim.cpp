#include "hexapod_sim.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <thread>

namespace hexapod::services {

const char* faultName(msg::SimFaultKind k) noexcept {
  switch (k) {
    case msg::FAULT_NONE:
      return "clear";
    case msg::FAULT_SENSOR_STUCK:
      return "sensor stuck";
    case msg::FAULT_SENSOR_DROP:
      return "sensor drop";
    case msg::FAULT_SENSOR_JUMP:
      return "sensor jump";
    case msg::FAULT_SENSOR_NOISE:
      return "sensor noise";
    case msg::FAULT_SENSOR_DRIFT:
      return "sensor drift";
    case msg::FAULT_ACTUATOR_DEAD:
      return "actuator dead";
    case msg::FAULT_ACTUATOR_SATURATED:
      return "actuator saturated";
    case msg::FAULT_ACTUATOR_PARTIAL:
      return "actuator partial";
  }
  return "unknown";
}

HexapodSim::HexapodSim(dds::Node& node, const dds::ServiceContext& ctx,
                       const HexapodSimParams& params)
    : params_(params),
      clock_(ctx.clock),
      cycle_(params.plant, 1.0 / params.rate_hz, params.environment),
      health_(node, ctx.name, ctx.heartbeat_hz, ctx.clock_offset_warn_s),
      drive_in_(node.reader<msg::SimActuatorDrive>(
          dds::topic::kSimActuatorDrive, dds::qos::kLoop,
          [this](const msg::SimActuatorDrive& d, const dds::fdds::SampleInfo&) {
            // Lockstep: only the answer to the current step may
            // wake the loop (an older drive, e.g. an actuator_io
            // watchdog brake, must not overwrite it).
            if (clock_ != dds::ClockMode::Lockstep ||
                d.header().source_seq() == expected_step_.load())
              drive_box_.put(d);
          })),
      fault_in_(
          node.reader<msg::SimFault>(dds::topic::kSimFault, dds::qos::kCommand,
                                     [this](const msg::SimFault& f, const dds::fdds::SampleInfo&) {
                                       std::lock_guard<std::mutex> l(fault_mutex_);
                                       faults_.push_back(f);
                                     })),
      telescope_in_(node.reader<msg::TelescopeState>(
          dds::topic::kTelescopeState, dds::qos::kTelescope,
          [this](const msg::TelescopeState& s, const dds::fdds::SampleInfo&) {
            telescope_box_.put(s);
          })),
      readings_out_(
          node.writer<msg::SimSensorReadings>(dds::topic::kSimSensorReadings, dds::qos::kLoop)),
      status_out_(
          node.writer<msg::SimActuatorStatus>(dds::topic::kSimActuatorStatus, dds::qos::kLoop)),
      truth_out_(node.writer<msg::SimTruth>(dds::topic::kSimTruth, dds::qos::kLoop)) {
  cycle_.plant().setBrake(true);
  spdlog::info(
      "hexapod_sim: {} clock, {} Hz, payload {} kg, elevation {:.3f} rad, actuator stiffness "
      "{:.3g} N/m",
      dds::toString(clock_), params.rate_hz, params.plant.payload.mass, params.plant.elevation,
      params.plant.actuator.stiffness);
  if (params.environment.wind)
    spdlog::info("hexapod_sim: wind on the payload, force rms {:.3g} {:.3g} {:.3g} N",
                 params.environment.wind->force_rms.x(), params.environment.wind->force_rms.y(),
                 params.environment.wind->force_rms.z());
  if (!params.environment.follow_telescope)
    spdlog::info("hexapod_sim: ignoring hexapod/TelescopeState (telescope.ignore_telescope_state)");
  health_.set(msg::STATE_ENABLED, msg::REASON_NONE, 0, dds::toString(clock_));
}

void HexapodSim::stop() {
  stop_.request();
  drive_box_.interrupt();
}

void HexapodSim::applyFaults() {
  std::vector<msg::SimFault> todo;
  {
    std::lock_guard<std::mutex> l(fault_mutex_);
    todo.swap(faults_);
  }
  plant::Plant& plant = cycle_.plant();
  for (const auto& f : todo) {
    try {
      applyFault(plant, f);
    } catch (const std::exception& e) {  // a bad channel or value: refused, the plant unchanged
      spdlog::error("fault injection {} refused: {}", f.command_id(), e.what());
    }
  }
}

void HexapodSim::applyFault(plant::Plant& plant, const msg::SimFault& f) {
  const int ch = static_cast<int>(f.channel());
  const double v = f.value();
  // Channels as the operator numbers them (1..6; 6 on the topic is every channel).
  spdlog::warn("fault injection {}: {} {} value {}", f.command_id(), faultName(f.kind()),
               f.channel() == 6 ? std::string("every channel") : fmt::format("channel {}", ch + 1),
               v);
  using plant::ActuatorFault;
  using plant::SensorFault;
  switch (f.kind()) {
    case msg::FAULT_NONE:
      if (f.channel() == 6)
        plant.clearFaults();
      else
        plant.clearFaults(ch);
      return;
    case msg::FAULT_SENSOR_STUCK:
      return plant.injectSensorFault(ch, SensorFault::Stuck);
    case msg::FAULT_SENSOR_DROP:
      return plant.injectSensorFault(ch, SensorFault::Dropped);
    case msg::FAULT_SENSOR_JUMP:
      return plant.injectSensorFault(ch, SensorFault::Jump, v);
    case msg::FAULT_SENSOR_NOISE:
      return plant.injectSensorFault(ch, SensorFault::Noise, v);
    case msg::FAULT_SENSOR_DRIFT:
      return plant.injectSensorFault(ch, SensorFault::Drift, v);
    case msg::FAULT_ACTUATOR_DEAD:
      return plant.injectActuatorFault(ch, ActuatorFault::Dead);
    case msg::FAULT_ACTUATOR_SATURATED:
      return plant.injectActuatorFault(ch, ActuatorFault::Saturated, v);
    case msg::FAULT_ACTUATOR_PARTIAL:
      return plant.injectActuatorFault(ch, ActuatorFault::Partial, v);
  }
  throw std::invalid_argument("unknown fault kind " + std::to_string(static_cast<int>(f.kind())));
}

void HexapodSim::publishOutputs() {
  cycle_.fillOutputs(dds::wallNs(), clock_ == dds::ClockMode::Lockstep);
  readings_out_->write(cycle_.readings());
  status_out_->write(cycle_.status());
  truth_out_->write(cycle_.truth());
}

void HexapodSim::stepWith(const msg::SimActuatorDrive& d) {
  applyFaults();
  if (telescope_box_.count() != telescope_seen_) {
    msg::TelescopeState s;
    if (telescope_box_.waitNewer(telescope_seen_, s, std::chrono::steady_clock::time_point{}))
      cycle_.onTelescope(s);
  }
  cycle_.step(d);
  expected_step_ = cycle_.steps();
  health_.cycle();
}

void HexapodSim::runRealTime() {
  dds::PeriodicClock clock(std::chrono::nanoseconds(static_cast<long long>(1e9 / params_.rate_hz)));
  msg::SimActuatorDrive drive;
  drive.brake(true);
  std::chrono::steady_clock::duration age{};
  const auto timeout =
      std::chrono::microseconds(static_cast<long long>(params_.drive_timeout_ms * 1e3));
  // The amplifiers' watchdog brakes on its own; a drive silent longer than the loop's latch
  // threshold (50 ms: a 10-20 ms host stall is not reported) is reported in Health, since then
  // nothing else says why the hardware is braked (actuator_io is dead or stopped).
  const auto report_after = std::chrono::milliseconds(50);
  bool reported = false;
  publishOutputs();
  while (!stop_.requested()) {
    health_.alive();  // the systemd watchdog is fed while this loop goes round
    const bool in_time = clock.wait();
    const bool got = drive_box_.latest(drive, &age);
    if (!got || age > timeout) {
      drive.brake(true);  // amplifiers' own watchdog
      if (got && age > report_after && !reported) {
        reported = true;
        health_.set(msg::STATE_DISABLED, msg::REASON_INPUT_MISSING, 1,
                    "drive silent for more than 50 ms: braked by the amplifiers' watchdog");
      }
    } else if (reported) {
      reported = false;
      health_.set(msg::STATE_ENABLED, msg::REASON_NONE, 0, dds::toString(clock_));
    }
    stepWith(drive);
    if (!in_time) health_.cycle(true);
    publishOutputs();
  }
}

void HexapodSim::runLockstep() {
  std::uint64_t seen = 0;
  msg::SimActuatorDrive drive;
  const auto resend =
      std::chrono::microseconds(static_cast<long long>(params_.lockstep_resend_ms * 1e3));
  // Paced: one step at most every step_wall; a stall is not made up by running faster after it.
  const bool paced = params_.lockstep_max_speed > 0;
  const auto step_wall =
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(
          paced ? 1.0 / (params_.rate_hz * params_.lockstep_max_speed) : 0.0));
  auto next_step = std::chrono::steady_clock::now();
  publishOutputs();
  auto deadline = std::chrono::steady_clock::now() + resend;
  while (!stop_.requested()) {
    health_.alive();  // the systemd watchdog is fed while this loop goes round
    if (drive_box_.waitNewer(seen, drive, deadline)) {
      if (drive.header().source_seq() != cycle_.steps()) continue;  // an answer to an older step
      if (paced) {
        next_step = std::max(next_step + step_wall, std::chrono::steady_clock::now());
        std::this_thread::sleep_until(next_step);
      }
      stepWith(drive);
      publishOutputs();
      deadline = std::chrono::steady_clock::now() + resend;
    } else if (!stop_.requested()) {
      publishOutputs();  // nobody answered (start-up, lost sample): send the same step again
      deadline = std::chrono::steady_clock::now() + resend;
    }
  }
}

void HexapodSim::run() {
  if (clock_ == dds::ClockMode::Lockstep)
    runLockstep();
  else
    runRealTime();
  spdlog::info("hexapod_sim: stopped after {} steps ({:.3f} s simulated)", cycle_.steps(),
               cycle_.plant().time());
}

}  // namespace hexapod::services
