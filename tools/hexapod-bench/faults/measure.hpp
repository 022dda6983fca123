#pragma once
// hexapod-bench faults: the figures of one scenario from what the observer kept (no DDS).
//   injection  lockstep: the first SimTruth sample with the fault active on the channel (the
//              simulator applies a SimFault between two steps); real time: the harness's own
//              steady clock when it sent the signal (kill -9, SIGSTOP).
//   safe       the first sample, after the injection, in which the amplifiers are braked (and
//              stay braked for 10 ms at least: a one-cycle blip is not a detection): a
//              SimActuatorStatus with brake_engaged, or in real time (whichever comes first,
//              and the only one when the simulator itself is the process killed) a
//              SimActuatorDrive with brake from actuator_io (in lockstep the simulator ignores
//              a drive for another step, so only its status says what the amplifiers did).
//   detect_ms  lockstep: (safe step - injection step) x period, simulated time; real time:
//              arrival here of the safe sample - injection, wall time (one DDS hop included).
//              A fault invisible while the channel stands still (a stuck sensor: its reading
//              is right until the length moves away from it) counts from the first step in
//              which it can be seen: its error (the true length's change since the injection)
//              passes the cross-check's instantaneous threshold on that channel (PlatformState
//              check_threshold_m), the smallest disagreement the actuators' side can tell from
//              its own error bounds (docs/faults.md). The time from the injection is kept too.
//   excursion  the largest distance of the true pose (SimTruth) from the reference, from the
//              injection to the end of the 1 s hold: the reference is the planned pose
//              (Setpoint.pose of the same step) before the safe sample and the true pose at
//              the safe sample after it; translation of the platform origin (um) and rotation
//              angle (urad), each its own maximum; when the brakes let go within the hold,
//              the window ends there (held is then false).
//   held       for 1 s from the safe sample every amplifier status is braked (the drive's brake
//              when the simulator is down) and the true pose stays within 10 um / 10 urad of
//              where it was at the safe sample.
#include "hexapod/plant/plant.hpp"
#include "observer.hpp"

#include <cstdint>
#include <string>

namespace hexapod::bench::faults {

struct Injection {
  bool lockstep = true;
  std::uint32_t sensor_mask = 0, actuator_mask = 0;  // lockstep: the channels injected
  std::uint64_t t_ns = 0;                            // real time: steady ns of the signal
  double period_s = 1e-3;
  int visible_channel = -1;  ///< lockstep, >= 0: count from the first step the fault shows in
};

struct Figures {
  bool injected = false;  // the injection was seen (lockstep: a truth sample with the fault)
  bool detected = false;
  double detect_ms = -1;
  double excursion_um = 0, excursion_urad = 0;
  bool held = false;
  std::uint64_t inject_seq = 0, safe_seq = 0, safe_ns = 0;
  // visible_channel: the first step the fault shows in (0: none before the safe one), its
  // error and threshold there, and the time from the injection to the safe step.
  std::uint64_t visible_seq = 0;
  double visible_error_um = 0, visible_threshold_um = 0, from_injection_ms = -1;
  std::string why;  // what fell short, for the note
};

/// Translation (m) and rotation angle (rad) between two poses.
double distanceM(const PoseRec& a, const PoseRec& b);
double angleRad(const PoseRec& a, const PoseRec& b);

/// The figures of one scenario; `hold_s` the hold asked for, `bound_m` / `bound_rad` the pose
/// bound of `held`.
Figures measure(const Series& s, const Injection& inj, double hold_s = 1.0, double bound_m = 10e-6,
                double bound_rad = 10e-6);

/// Largest excursion of the true pose from the planned pose over [from_seq, to_seq] (a fault
/// never detected).
void excursionFromPlan(const Series& s, std::uint64_t from_seq, std::uint64_t to_seq, double& um,
                       double& urad);

/// Largest excursion of the true pose from the true pose at `from_seq`, over the samples from
/// it on (the fuzzed scenario, holding: garbage must move nothing). False when that sample is
/// missing.
bool excursionFromPose(const Series& s, std::uint64_t from_seq, double& um, double& urad);

/// The actuator scenarios' goal: the model's bound of the excursion before the brakes bite
/// (plant::brakeBound, docs/actuator_faults.md) for the case measured: the force the faulty
/// drive delivered in the step before the fault (SimActuatorStatus), the pose and velocity
/// then (SimTruth), the fault time = the steps from the injection to the braked status (the
/// model's brake bites at once), the plant the simulator runs. `bound_*` adds the largest
/// offset of the bench's references (the plan until the safe command, the pose at it after)
/// from the pose at the fault, so the measured excursion can be held against it.
struct ActuatorBound {
  bool ok = false;
  double force_n = 0, change_n = 0, fault_ms = 0;
  double model_um = 0, model_urad = 0;    // about the pose at the fault
  double offset_um = 0, offset_urad = 0;  // the references' offset from it
  double bound_um = 0, bound_urad = 0;    // model + offset
  std::string why;                        // !ok: why there is no bound
};

ActuatorBound actuatorBound(const Series& s, const Figures& f, const plant::PlantParams& plant,
                            plant::ActuatorFault kind, double value, int leg, double period_s);

}  // namespace hexapod::bench::faults
