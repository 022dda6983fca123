#include "measure.hpp"

#include "hexapod/kinematics/pose.hpp"
#include "hexapod/plant/brake_bound.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

namespace hexapod::bench::faults {

double distanceM(const PoseRec& a, const PoseRec& b) { return (a.position - b.position).norm(); }

double angleRad(const PoseRec& a, const PoseRec& b) {
  return a.rotation.normalized().angularDistance(b.rotation.normalized());
}

namespace {

constexpr double kMinBrakeS = 10e-3;  // a brake shorter than this is a blip, not a detection

// First sample per step (lockstep resends a step when nobody answered in time).
std::map<std::uint64_t, PoseRec> bySeq(const std::vector<PoseRec>& v) {
  std::map<std::uint64_t, PoseRec> m;
  for (const auto& r : v) m.emplace(r.seq, r);
  return m;
}

// The plan for step `seq`: the newest setpoint computed at or before it.
const PoseRec* planAt(const std::map<std::uint64_t, PoseRec>& plan, std::uint64_t seq) {
  auto it = plan.upper_bound(seq);
  if (it == plan.begin()) return nullptr;
  return &std::prev(it)->second;
}

// Real time: the newest setpoint that had arrived when the truth sample did (the planner stamps
// its setpoints with the newest estimate's sequence, which stops when the estimator does).
const PoseRec* planArrived(const std::vector<PoseRec>& setpoints, std::uint64_t recv_ns) {
  auto it = std::upper_bound(setpoints.begin(), setpoints.end(), recv_ns,
                             [](std::uint64_t t, const PoseRec& r) { return t < r.recv_ns; });
  if (it == setpoints.begin()) return nullptr;
  return &*std::prev(it);
}

}  // namespace

void excursionFromPlan(const Series& s, std::uint64_t from_seq, std::uint64_t to_seq, double& um,
                       double& urad) {
  const auto truth = bySeq(s.truth);
  std::map<std::uint64_t, PoseRec> plan;
  for (const auto& r : s.setpoint) plan[r.seq] = r;  // newest per step
  um = urad = 0;
  for (auto it = truth.lower_bound(from_seq); it != truth.end() && it->first <= to_seq; ++it) {
    const PoseRec* ref = planAt(plan, it->first);
    if (!ref) continue;
    um = std::max(um, distanceM(it->second, *ref) * 1e6);
    urad = std::max(urad, angleRad(it->second, *ref) * 1e6);
  }
}

bool excursionFromPose(const Series& s, std::uint64_t from_seq, double& um, double& urad) {
  const auto truth = bySeq(s.truth);
  um = urad = 0;
  const auto start = truth.lower_bound(from_seq);
  if (start == truth.end()) return false;
  for (auto it = start; it != truth.end(); ++it) {
    um = std::max(um, distanceM(it->second, start->second) * 1e6);
    urad = std::max(urad, angleRad(it->second, start->second) * 1e6);
  }
  return true;
}

Figures measure(const Series& s, const Injection& inj, double hold_s, double bound_m,
                double bound_rad) {
  Figures f;
  const auto truth = bySeq(s.truth);
  std::map<std::uint64_t, PoseRec> plan;
  for (const auto& r : s.setpoint) plan[r.seq] = r;

  // Injection.
  const std::uint64_t none_seen = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t f_seq = 0;
  if (inj.lockstep) {
    for (const auto& [seq, t] : truth)
      if ((t.sensor_fault & inj.sensor_mask) || (t.actuator_fault & inj.actuator_mask)) {
        f_seq = seq;
        f.injected = true;
        break;
      }
    if (!f.injected) {
      f.why = "the fault never showed in SimTruth";
      return f;
    }
  } else {
    f.injected = true;
    f_seq = std::numeric_limits<std::uint64_t>::max();
    for (const auto& r : s.truth)
      if (r.recv_ns >= inj.t_ns) f_seq = std::min(f_seq, r.seq);
    if (f_seq == std::numeric_limits<std::uint64_t>::max()) f_seq = none_seen;
  }
  f.inject_seq = f_seq;

  // The first safe sample after it.
  const std::uint64_t none = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t safe_seq = none, safe_ns = none;
  auto after = [&](const BrakeRec& r, std::uint64_t seq) {
    return inj.lockstep ? seq >= f_seq : r.recv_ns >= inj.t_ns;
  };
  auto better = [&](std::uint64_t seq, std::uint64_t ns) {
    if (inj.lockstep ? seq < safe_seq : ns < safe_ns) {
      safe_seq = seq;
      safe_ns = ns;
    }
  };
  // A brake counts when it lasts kMinBrake: a one-cycle blip (actuator_io's wall-clock
  // watchdog firing on a host stall, which it does in lockstep too) is not the fault's
  // detection. Per source, in its own order (steps in lockstep, arrival in real time).
  std::uint64_t blips = 0;
  auto firstLasting = [&](const std::vector<BrakeRec>& recs, std::uint64_t shift) {
    std::vector<BrakeRec> v;
    for (const auto& r : recs)
      if (after(r, r.seq + shift))
        v.push_back(BrakeRec{r.seq + shift, r.recv_ns, r.brake, r.force_n});
    auto key = [&](const BrakeRec& r) { return inj.lockstep ? r.seq * 1'000'000 : r.recv_ns; };
    std::stable_sort(v.begin(), v.end(),
                     [&](const BrakeRec& a, const BrakeRec& b) { return key(a) < key(b); });
    const std::uint64_t min_ns = static_cast<std::uint64_t>(kMinBrakeS * 1e9);
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!v[i].brake) continue;
      bool lasts = true;
      for (std::size_t j = i + 1; j < v.size() && key(v[j]) <= key(v[i]) + min_ns; ++j)
        if (!v[j].brake) lasts = false;
      if (lasts) return better(v[i].seq, v[i].recv_ns);
      ++blips;
    }
  };
  firstLasting(s.status, 0);
  // A drive answering step k takes effect in step k + 1. In lockstep the status alone says
  // what the amplifiers did: the simulator ignores a drive for another step (an actuator_io
  // watchdog brake for a step already answered), so such a drive reached nothing.
  if (!inj.lockstep) firstLasting(s.drive, 1);
  if (blips > 0) f.why = fmt::format("{} brake samples shorter than 10 ms ignored", blips);
  f.detected = safe_seq != none;
  const std::uint64_t hold_steps = static_cast<std::uint64_t>(std::llround(hold_s / inj.period_s));
  const std::uint64_t hold_ns = static_cast<std::uint64_t>(hold_s * 1e9);
  if (!f.detected) {
    f.why = f.why.empty() ? "no brake reached the amplifiers"
                          : "no lasting brake reached the amplifiers; " + f.why;
    double um = 0, urad = 0;
    excursionFromPlan(s, f_seq, none, um, urad);
    f.excursion_um = um;
    f.excursion_urad = urad;
    return f;
  }
  f.safe_seq = safe_seq;
  f.safe_ns = safe_ns;
  f.detect_ms = inj.lockstep ? static_cast<double>(safe_seq - f_seq) * inj.period_s * 1e3
                             : static_cast<double>(safe_ns - inj.t_ns) * 1e-6;
  if (inj.lockstep && inj.visible_channel >= 0 && inj.visible_channel < 6) {
    f.from_injection_ms = f.detect_ms;
    const auto n = static_cast<std::size_t>(inj.visible_channel);
    std::map<std::uint64_t, double> threshold;
    for (const auto& c : s.check) threshold.emplace(c.seq, c.threshold_m[n]);
    const auto at_inj = truth.find(f_seq);  // present: the injection was found in truth
    for (auto it = at_inj; it != truth.end() && it->first <= safe_seq; ++it) {
      const auto t = threshold.find(it->first);
      if (t == threshold.end() || !(t->second > 0)) continue;
      const double e = std::abs(it->second.sensor_length[n] - at_inj->second.sensor_length[n]);
      if (e > t->second) {
        f.visible_seq = it->first;
        f.visible_error_um = e * 1e6;
        f.visible_threshold_um = t->second * 1e6;
        f.detect_ms = static_cast<double>(safe_seq - it->first) * inj.period_s * 1e3;
        break;
      }
    }
  }

  // Held: braked all through the hold, which must have been seen to its end.
  // The simulator down (no status after the safe sample): the drives are what is left.
  const bool sim_down =
      !inj.lockstep && std::none_of(s.status.begin(), s.status.end(),
                                    [&](const BrakeRec& r) { return r.recv_ns >= safe_ns; });
  const auto& brakes = sim_down || s.status.empty() ? s.drive : s.status;
  bool all_braked = true, seen_end = false;
  double released_ms = 0;
  std::uint64_t released_seq = none, released_ns = none;
  // Real time: the simulator applies the newest drive at its next tick, so the status of a step
  // or two after the safe one may still show the step in flight.
  const std::uint64_t in_flight = inj.lockstep ? 0 : 2;
  for (const auto& r : brakes) {
    const std::uint64_t seq = &brakes == &s.drive ? r.seq + 1 : r.seq;
    const bool in = inj.lockstep ? seq >= safe_seq && seq <= safe_seq + hold_steps
                                 : seq >= safe_seq + in_flight && r.recv_ns >= safe_ns &&
                                       r.recv_ns <= safe_ns + hold_ns;
    if (in && !r.brake && all_braked) {
      all_braked = false;
      released_seq = seq;
      released_ns = r.recv_ns;
      released_ms = inj.lockstep ? static_cast<double>(seq - safe_seq) * inj.period_s * 1e3
                                 : static_cast<double>(r.recv_ns - safe_ns) * 1e-6;
    }
    if (inj.lockstep ? seq >= safe_seq + hold_steps : r.recv_ns >= safe_ns + hold_ns * 95 / 100)
      seen_end = true;
  }
  // Excursion (up to the release, if any): planned pose before the safe sample, the pose at it
  // afterwards. A safe state that did not hold ends the window where the brakes let go: what
  // follows is the loop running again (held says so), not the fault's excursion.
  auto in_hold = [&](std::uint64_t seq, std::uint64_t ns) {
    return inj.lockstep ? seq <= safe_seq + hold_steps && seq < released_seq
                        : ns <= safe_ns + hold_ns && ns < released_ns;
  };
  const auto at_safe = truth.lower_bound(safe_seq);
  const PoseRec* held_ref = at_safe != truth.end() ? &at_safe->second : nullptr;
  double hold_um = 0, hold_urad = 0;
  for (auto it = truth.lower_bound(f_seq); it != truth.end(); ++it) {
    const PoseRec& t = it->second;
    if (!in_hold(t.seq, t.recv_ns)) break;
    const PoseRec* ref = t.seq >= safe_seq ? held_ref
                         : inj.lockstep    ? planAt(plan, t.seq)
                                           : planArrived(s.setpoint, t.recv_ns);
    if (!ref) continue;
    f.excursion_um = std::max(f.excursion_um, distanceM(t, *ref) * 1e6);
    f.excursion_urad = std::max(f.excursion_urad, angleRad(t, *ref) * 1e6);
    if (t.seq >= safe_seq) {
      hold_um = std::max(hold_um, distanceM(t, *ref) * 1e6);
      hold_urad = std::max(hold_urad, angleRad(t, *ref) * 1e6);
    }
  }

  // With the simulator down actuator_io only sends drives while it has input, so held is "no
  // unbraked drive in the hold", without an end to see.
  if (&brakes == &s.drive) seen_end = true;
  const bool in_bound = hold_um <= bound_m * 1e6 && hold_urad <= bound_rad * 1e6;
  f.held = all_braked && seen_end && in_bound;
  std::string held_why;
  if (!all_braked)
    held_why = fmt::format("brakes released {:.0f} ms after the safe command", released_ms);
  else if (!seen_end)
    held_why = "the hold was not observed to its end";
  else if (!in_bound)
    held_why = fmt::format("moved {:.1f} um / {:.1f} urad while braked", hold_um, hold_urad);
  if (!held_why.empty()) f.why = f.why.empty() ? held_why : held_why + "; " + f.why;
  return f;
}

namespace {
Pose toPose(const PoseRec& r) {
  Pose p;
  p.position = r.position;
  p.rotation = r.rotation.normalized();
  return p;
}
}  // namespace

ActuatorBound actuatorBound(const Series& s, const Figures& f, const plant::PlantParams& plant,
                            plant::ActuatorFault kind, double value, int leg, double period_s) {
  ActuatorBound b;
  if (!f.detected || f.inject_seq < 2) {
    b.why = "no bound: the fault was not detected";
    return b;
  }
  const auto truth = bySeq(s.truth);
  std::map<std::uint64_t, const BrakeRec*> status;
  for (const auto& r : s.status) status.emplace(r.seq, &r);
  // The last sample before the faulty step: the drive force the fault changes, the pose the
  // bound is about, and (with the one before) the platform's velocity then.
  const auto at = truth.find(f.inject_seq - 1), before = truth.find(f.inject_seq - 2);
  const auto st = status.find(f.inject_seq - 1);
  const auto safe = truth.lower_bound(f.safe_seq);
  if (at == truth.end() || before == truth.end() || st == status.end() || safe == truth.end()) {
    b.why = "no bound: the samples before the fault or at the safe command are missing";
    return b;
  }
  const Pose fault_pose = toPose(at->second);
  const Vector6d twist = difference(fault_pose, toPose(before->second)) / period_s;
  b.force_n = st->second->force_n[static_cast<std::size_t>(leg)];
  b.fault_ms = static_cast<double>(f.safe_seq - f.inject_seq) * period_s * 1e3;
  try {
    b.change_n = plant::faultForceChange(kind, value, b.force_n, plant.actuator.force_limit);
    const plant::BrakeBound m = plant::brakeBound(plant.actuator, plant.actuators, fault_pose, leg,
                                                  b.change_n, twist, b.fault_ms * 1e-3);
    b.model_um = m.translation_m * 1e6;
    b.model_urad = m.rotation_rad * 1e6;
  } catch (const std::invalid_argument& e) {
    b.why = std::string("no bound: ") + e.what();
    return b;
  }
  // The bench's references are not the pose at the fault: the plan before the safe command,
  // the pose at it afterwards. Each is off the fault's pose by what is measured here, so the
  // excursion against them is within the model's bound plus the largest of those offsets.
  std::map<std::uint64_t, PoseRec> plan;
  for (const auto& r : s.setpoint) plan[r.seq] = r;
  auto offset = [&](const PoseRec& ref) {
    b.offset_um = std::max(b.offset_um, distanceM(ref, at->second) * 1e6);
    b.offset_urad = std::max(b.offset_urad, angleRad(ref, at->second) * 1e6);
  };
  offset(safe->second);
  for (std::uint64_t seq = f.inject_seq; seq < f.safe_seq; ++seq)
    if (const PoseRec* ref = planAt(plan, seq)) offset(*ref);
  b.bound_um = b.model_um + b.offset_um;
  b.bound_urad = b.model_urad + b.offset_urad;
  b.ok = true;
  return b;
}

}  // namespace hexapod::bench::faults
