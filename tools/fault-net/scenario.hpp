#pragma once
// hexapod-fault-probe's parts: its options, the JSON result, the observer of the simulator's
// truth and drives (first brake, excursion) and the check of the recording with hexapod-log.
#include "hexapod/dds/node.hpp"

#include <fmt/format.h>

#include <chrono>
#include <deque>
#include <mutex>
#include <optional>
#include <string>

namespace hexapod::faultprobe {

struct Options {
  int domain = -1;
  std::string profile, name, recording, hexapod_log;
  std::string inject, heal;   // net
  double speed_mps = 0.5e-3;  // net: the move's velocity limit (hexapod-bench faults' default)
  double move_m = 3e-3;       // net: the move along z the fault interrupts
  std::string fill;           // disk
};

/// One entry of hexapod-bench faults' results; print() writes it as the last line and returns
/// the exit code: 0 when detected, held, recorded and recovered, 1 otherwise.
struct Result {
  std::string name, clock;
  bool detected = false, held = false, recorded = false, recovered = false;
  double detect_ms = -1, excursion_um = 0, excursion_urad = 0;
  int print(const std::string& note) const;
};

/// What the observer saw between arm() and disarm().
struct Window {
  bool braked = false;    ///< moving: in a run of braked drives now; holding: any braked drive
  double detect_ms = -1;  ///< arm -> the start of the (latest) run of braked drives, wall ms
  /// Before the first brake (moving): |truth - planned pose| (see planned()), the loop's
  /// following error included (hence the baseline). After it, or holding: |truth - the reference
  /// pose|.
  double pre_um = 0, pre_urad = 0, post_um = 0, post_urad = 0;
  /// Moving: |truth - planned pose| over the whole window, brakes or not (a fault carried
  /// through, with or without short holds).
  double track_um = 0, track_urad = 0;
  /// |truth - the path the tracker received|: the distance to the polyline of the setpoints
  /// that arrived here (in the tracker's namespace), over the whole window. Being behind on
  /// that path is not counted (every pose on it was checked by the planner and the controller);
  /// leaving it, or running past its newest pose, is (docs/faults.md, "network faults").
  double path_um = 0, path_urad = 0;
  /// Largest lag along the received path: the arrival of its newest setpoint - the arrival of
  /// the setpoint nearest the truth, ms (informational: lag is not an excursion).
  double lag_ms = 0;
  /// The first missing sample (the arrival of the last setpoint before the latest run of
  /// braked drives + one 1 ms period) -> the start of that run, wall ms.
  double missing_ms = -1;
  std::uint64_t holds = 0;  ///< runs of braked drives that ended in FORCE again (moving)
  double hold_s = 0;        ///< how long the current run of braked drives has lasted
  std::uint64_t brake_drives = 0;
};

/// Subscribes to SimActuatorDrive, SimTruth and Setpoint; measures on arrival (steady clock).
class Observer {
 public:
  explicit Observer(dds::Node& node);
  /// Following error baseline: the largest |truth - latest setpoint| between the calls
  /// (pre_um, pre_urad of the returned window).
  void baselineStart();
  Window baselineEnd();
  /// Moving: the reference is the latest setpoint until the first brake, then the truth at it.
  void arm(std::chrono::steady_clock::time_point t);
  /// Holding: the reference is the true pose now.
  void armHold(std::chrono::steady_clock::time_point t);
  bool braked() const;
  /// Start of the current run of braked drives.
  std::chrono::steady_clock::time_point brakeStart() const;
  Window disarm();

 private:
  enum class Mode { Off, Baseline, Moving, Holding };
  void onDrive(const msg::SimActuatorDrive& d);
  void onTruth(const msg::SimTruth& t);
  mutable std::mutex m_;
  Mode mode_ = Mode::Off;
  std::chrono::steady_clock::time_point t0_, brake_at_;
  /// The planned pose now: the latest setpoint moved on along its path (the velocity of the
  /// last two setpoints, by their sequence at 1 ms) for the time since it arrived, so that a
  /// fault that stops the setpoints does not count the planned motion as an excursion.
  std::optional<msg::PlatformPose> planned(std::chrono::steady_clock::time_point now) const;
  struct PathPoint {
    msg::PlatformPose pose;
    std::chrono::steady_clock::time_point at;
  };
  /// The received setpoints, newest last (the last kPathPoints).
  std::deque<PathPoint> path_;
  void onPath(const msg::PlatformPose& truth);
  std::optional<msg::PlatformPose> setpoint_, prev_setpoint_, ref_, truth_;
  std::uint64_t setpoint_seq_ = 0, prev_setpoint_seq_ = 0;
  std::chrono::steady_clock::time_point setpoint_at_;
  Window w_;
  std::unique_ptr<dds::Reader<msg::SimActuatorDrive>> drive_in_;
  std::unique_ptr<dds::Reader<msg::SimTruth>> truth_in_;
  std::unique_ptr<dds::Reader<msg::Setpoint>> setpoint_in_;
};

struct LogCheck {
  bool ok = false;
  std::string what;
};
/// `hexapod-log info DIR --events` exits 0 (readable, no damage) and, unless `needle`
/// is empty, the recording holds it: "STATE_FAULT" in the Health of a loop service (export),
/// other text in the events (info --events).
LogCheck checkRecording(const std::string& hexapod_log, const std::string& dir,
                        const std::string& needle);

}  // namespace hexapod::faultprobe
