#pragma once
// hexapod-run's live status line from the running system: what the Monitor sees plus the
// planner's HexapodStatus, turned into LiveStatus (live_status.hpp formats and writes it).
#include "hexapod/dds/monitor.hpp"
#include "live_status.hpp"

#include <atomic>
#include <memory>
#include <string>
#include <utility>

namespace hexapod::run {

/// Pose error true (simulator) vs. setpoint: um (origin), urad; false before both exist.
bool poseError(const dds::Monitor& m, double& um, double& urad);

/// The live status line: the hexapod's state (the planner's HexapodStatus, which the Monitor
/// does not watch), each service's Health state, the pose error and the loop's timing.
class Live {
 public:
  /// Writes on stderr: a rewritten line when it is a terminal, else plain lines.
  Live(dds::Node& node, const dds::Monitor& mon);
  /// The line for `step` at `elapsed_s` since the start (throttled on a pipe).
  void print(const std::string& step, double elapsed_s);
  /// Ends the live output before other text (a line break after a terminal line).
  void finish();

 private:
  const dds::Monitor& mon_;
  LiveWriter writer_;
  std::atomic<HexapodState> hexapod_{HexapodState::Unknown};
  std::unique_ptr<dds::Reader<msg::HexapodStatus>> status_;
};

}  // namespace hexapod::run
