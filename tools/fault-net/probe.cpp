// hexapod-fault-probe: the measuring participant of the fault scenarios that tools/fault-net/run
// sets up (network faults between two namespaces, the recorder's disk filling). The script owns
// the environment (namespaces, iptables, tmpfs, processes); this probe drives the system over
// the TCS interface, injects through the command the script gives it, and measures what the
// issue's table asks (docs/faults.md): detect_ms, excursion, held, recorded, recovered. Its last
// line is one JSON object with the keys of hexapod-bench faults' results.
//
//   net:  enable, start a move (--move, 3 mm, at --speed, 0.5 mm/s), run --inject while moving.
//   What counts (docs/faults.md,
//         "network faults"): the tracker can only be where the setpoints it received tell it,
//         so the excursion is the distance of the true pose (SimTruth) from the path it
//         received (the polyline of the setpoints that arrived in the tracker's namespace),
//         beyond the same figure before the injection: being behind on that path (a 20 ms delay,
//         a hold) is lag, reported in the note, not an excursion; leaving the path or running
//         past its newest pose is. Latched (the controller in FAULT at the end of the window):
//         detect_ms = wall time from the first missing setpoint (the last arrival + 1 ms) to
//         the start of the run of braked SimActuatorDrive samples that latched; then 1 s held
//         within 10 um of the pose at the brake, and nothing moves after --heal until the TCS
//         clears (2 s). Carried through: no latch, the excursion over the window is the harm.
//         Then --heal, TCS clear, enable, home.
//   disk: enable and hold; fill the recorder's filesystem (--fill FILE, written until ENOSPC);
//         detect_ms = from the filesystem being full to the recorder's Health FAULT "disk full"
//         seen here; the loop's Health and in-time figures before and while full; excursion of
//         the true pose from where it held; then free the space and wait for the recorder to
//         record again (a new segment).
// Run it in the tracker namespace (it must see SimTruth and SimActuatorDrive without the fault).
#include "hexapod/cli/app.hpp"
#include "hexapod/dds/monitor.hpp"
#include "hexapod/kinematics/pose.hpp"
#include "scenario.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <fstream>

namespace hexapod::faultprobe {
namespace {

using Clock = std::chrono::steady_clock;

// Blocks until the command's final acknowledgement; false (with why) otherwise.
bool command(dds::Monitor& m, msg::CommandKind kind, double dz, std::string& why,
             std::chrono::seconds timeout = std::chrono::seconds(30)) {
  msg::HexapodCommand c;
  c.kind(kind);
  c.target().translation_m({0, 0, dz});
  const auto id = m.send(c);
  msg::CommandAck a;
  if (!m.waitAck(id, {msg::ACK_COMPLETED, msg::ACK_REJECTED, msg::ACK_FAILED}, timeout, &a)) {
    why = fmt::format("command {} timed out", static_cast<int>(kind));
    return false;
  }
  if (a.result() != msg::ACK_COMPLETED) {
    why = fmt::format("command {}: {}", static_cast<int>(kind), a.reason().to_string());
    return false;
  }
  return true;
}

const std::vector<std::string> kLoop = {"hexapod_sim", "encoder_io",  "state_estimator",
                                        "controller",  "actuator_io", "trajectory_planner"};

// What both scenarios start with: this participant (the TCS monitor and the observer), the
// system up (Health of every service in `services` and the loop topics) and enabled.
struct Probe {
  explicit Probe(const Options& o)
      : node({o.domain, o.profile, "hexapod.participant", "fault-probe", 0}), m(node), obs(node) {}
  bool enable(const std::vector<std::string>& services, std::string& why) {
    if (!m.waitReady(services, std::chrono::seconds(60))) {
      why = "the system did not come up (Health of every service and the loop topics)";
      return false;
    }
    std::this_thread::sleep_for(std::chrono::seconds(2));  // discovery stalls the loop briefly
    return command(m, msg::CMD_ENABLE, 0, why);
  }
  /// The newest Health of `service` (default: STATE_STARTING when none came).
  msg::Health health(const char* service) {
    const auto h = m.health();
    const auto it = h.find(service);
    return it == h.end() ? msg::Health{} : it->second;
  }
  dds::Node node;
  dds::Monitor m;
  Observer obs;
};

int runNet(const Options& o) {
  Result r{o.name, "realtime"};
  Probe p(o);
  auto& m = p.m;
  auto& obs = p.obs;
  std::string why;
  if (!p.enable(kLoop, why)) return r.print("not run: " + why);

  // The move's speed: a tracking-like rate by default, as in hexapod-bench faults' other
  // scenarios (what a fault costs before the brake grows with it: --speed 10mm/s for a slew).
  msg::HexapodCommand lim;
  lim.kind(msg::CMD_SET_LIMITS);
  lim.limits().translation_velocity_mps(o.speed_mps);
  const auto lim_id = m.send(lim);
  msg::CommandAck la;
  if (!m.waitAck(lim_id, {msg::ACK_COMPLETED, msg::ACK_REJECTED}, std::chrono::seconds(10), &la) ||
      la.result() != msg::ACK_COMPLETED)
    return r.print(fmt::format("not run: SET_LIMITS {} m/s refused", o.speed_mps));
  msg::HexapodCommand mv;
  mv.kind(msg::CMD_MOVE_RELATIVE);
  mv.target().translation_m({0, 0, o.move_m});
  const auto move_id = m.send(mv);
  if (!m.waitAck(move_id, {msg::ACK_ACCEPTED}, std::chrono::seconds(10)))
    return r.print(fmt::format("not run: the {} mm move was not accepted", 1e3 * o.move_m));
  std::this_thread::sleep_for(std::chrono::milliseconds(700));  // cruising

  obs.baselineStart();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const Window base = obs.baselineEnd();
  const auto state_of = [&](const char* service) { return p.health(service).state(); };
  // A host stall before the injection (a latch, a hold) would be taken for the fault's doing.
  if (base.brake_drives > 0 || state_of("controller") != msg::STATE_ENABLED ||
      state_of("trajectory_planner") != msg::STATE_ENABLED)
    return r.print(fmt::format(
        "not run: the loop was not moving freely before the injection ({} braked drives in the "
        "300 ms before; a host stall, see the services' logs)",
        base.brake_drives));
  // Armed before the injection command starts: its first iptables rule already cuts, and the
  // command takes tens of ms (two `ip netns exec`): detect_ms includes that, an upper bound.
  const auto t_inj = Clock::now();
  obs.arm(t_inj);
  if (std::system(o.inject.c_str()) != 0) return r.print("not run: the injection failed");
  // Window: up to 1.5 s for a brake, then until a run of braked drives has lasted 1 s (3 s at
  // most: short holds that end in FORCE again do not count).
  dds::Monitor::waitUntil([&] { return obs.braked(); }, std::chrono::milliseconds(1500));
  dds::Monitor::waitUntil(
      [&] {
        return !obs.braked() ? Clock::now() > t_inj + std::chrono::milliseconds(1500)
                             : Clock::now() > obs.brakeStart() + std::chrono::milliseconds(1020);
      },
      std::chrono::seconds(3));
  const Window w = obs.disarm();
  // Latched: the controller holds in FAULT (its safe state) at the end of the window; else the
  // fault was carried through, with or without short holds (a stale input resumes < 250 ms).
  // The planner's lost-tracker FAULT counts too (it lets go: the controller is then DISABLED).
  const bool latched = p.health("controller").state() == msg::STATE_FAULT ||
                       p.health("trajectory_planner").state() == msg::STATE_FAULT;
  if (std::system(o.heal.c_str()) != 0) return r.print("heal failed: the network stays faulty");

  // Nothing may move on the heal: the controller stays latched until the TCS re-enables (its
  // enable edge), the planner in FAULT sends enable false; measured until the CLEAR below.
  Window healed;
  if (latched) obs.armHold(Clock::now());
  std::this_thread::sleep_for(std::chrono::seconds(2));
  if (latched) healed = obs.disarm();

  std::string note;
  // Lag along the received path is no excursion (docs/faults.md, "network faults").
  const double path_um = std::max(0.0, w.path_um - base.path_um);
  const double path_urad = std::max(0.0, w.path_urad - base.path_urad);
  if (latched) {
    // Excursion: off (or past the newest pose of) the path the tracker received, beyond the
    // same figure before the injection; from the pose at the brake during the 1 s hold; and
    // from it after the heal until the TCS's clear.
    r.detected = w.braked;
    r.detect_ms = w.braked ? w.missing_ms : -1;
    r.excursion_um = std::max({path_um, w.post_um, healed.post_um});
    r.excursion_urad = std::max({path_urad, w.post_urad, healed.post_urad});
    // Held: braked for 1 s without a FORCE drive, within 10 um of the pose at the brake, and
    // still there after the heal.
    r.held = w.braked && w.hold_s >= 1.0 && w.post_um <= 10 && healed.post_um <= 10;
    note = fmt::format(
        "latched: braked {:.1f} ms after the first missing setpoint ({:.1f} ms after the "
        "injection command started; {} short holds before); off the received path {:.2f} um / "
        "{:.1f} urad ({:.2f} um before the injection, subtracted), behind on it up to {:.1f} ms; "
        "{:.2f} um / {:.1f} urad from the pose at the brake over {:.2f} s of braked drives; "
        "{:.2f} um after the heal until the clear; |truth - the dome's plan run on| {:.1f} um "
        "(not harm: the tracker cannot follow a plan it does not receive)",
        w.missing_ms, w.detect_ms, w.holds, w.path_um, w.path_urad, base.path_um, w.lag_ms,
        w.post_um, w.post_urad, w.hold_s, healed.post_um, w.pre_um);
  } else {
    // Carried through: nothing latched; harmless when the pose kept within 10 um, 10 urad of
    // the path the tracker received (beyond the figure before), short holds included.
    r.excursion_um = path_um;
    r.excursion_urad = path_urad;
    r.held = r.excursion_um <= 10 && r.excursion_urad <= 10;
    r.detected = r.held;  // nothing to detect when nothing comes to harm
    r.detect_ms = w.braked ? w.missing_ms : -1;
    note = fmt::format(
        "carried through (no latch): {} braked drives in {} short holds{}; off the received "
        "path {:.2f} um / {:.1f} urad ({:.2f} um before the injection, subtracted), behind on it "
        "up to {:.1f} ms ({:.1f} ms before); |truth - the dome's plan| {:.1f} um ({:.1f} before); "
        "{}",
        w.brake_drives, w.holds,
        w.brake_drives ? fmt::format(" (the last {:.1f} ms after a missing setpoint)", w.missing_ms)
                       : "",
        w.path_um, w.path_urad, base.path_um, w.lag_ms, base.lag_ms, w.track_um, base.pre_um,
        r.held ? "without harm" : "the pose left the received path by more than 10 um");
  }

  // Recovery: the link is back; Fast DDS resumes on the existing participants (the lease, 5 s,
  // is longer than the fault). CLEAR_FAULT is refused when nothing latched: that is fine.
  if (!latched) m.waitAck(move_id, {msg::ACK_COMPLETED, msg::ACK_FAILED}, std::chrono::seconds(40));
  std::string ignored;
  command(m, msg::CMD_CLEAR_FAULT, 0, ignored);
  const bool rec_ok = command(m, msg::CMD_ENABLE, 0, why) && command(m, msg::CMD_HOME, 0, why);
  r.recovered = rec_ok;
  note += rec_ok ? "; recovered: clear, enable, home completed" : "; recovery: " + why;

  // Recorded: the recorder (dome) has the controller's FAULT, or for a carried-through fault
  // the recording covers the window (gaps counted).
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the recorder's flush
  const LogCheck lc = checkRecording(o.hexapod_log, o.recording, latched ? "STATE_FAULT" : "");
  r.recorded = lc.ok;
  note += "; recording: " + lc.what;
  return r.print(note);
}

int runDisk(const Options& o) {
  Result r{o.name, "realtime"};
  Probe p(o);
  auto& m = p.m;
  auto& obs = p.obs;
  std::string why;
  std::vector<std::string> services = kLoop;
  services.push_back("recorder");
  if (!p.enable(services, why)) return r.print("not run: " + why);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  auto recorder = [&] { return p.health("recorder"); };
  if (recorder().state() != msg::STATE_ENABLED) return r.print("not run: recorder not recording");

  const auto frac = [](const dds::LoopStats& s) {
    return s.commands ? static_cast<double>(s.in_time) / static_cast<double>(s.commands) : 0.0;
  };
  // The 2 s before as the machine's own baseline: on a loaded host stalls make the controller
  // hold (brake) for a few cycles now and then, disk or no disk.
  obs.armHold(Clock::now());
  m.resetStats();
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const dds::LoopStats before = m.loopStats();
  const Window base = obs.disarm();

  obs.armHold(Clock::now());
  m.resetStats();
  // Fill the filesystem: 64 KiB writes until ENOSPC.
  const int fd = ::open(o.fill.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return r.print("not run: cannot create " + o.fill);
  const std::string chunk(65536, 'f');
  std::uint64_t filled = 0;
  int err = 0;
  while (true) {
    const ssize_t n = ::write(fd, chunk.data(), chunk.size());
    if (n <= 0) {
      err = n < 0 ? errno : ENOSPC;
      break;
    }
    filled += static_cast<std::uint64_t>(n);
  }
  ::close(fd);
  const auto t_full = Clock::now();
  if (err != ENOSPC) return r.print(fmt::format("not run: filling stopped: {}", strerror(err)));
  const bool reported = dds::Monitor::waitUntil(
      [&] {
        const auto h = recorder();
        return h.state() == msg::STATE_FAULT &&
               h.text().to_string().find("disk full") != std::string::npos;
      },
      std::chrono::seconds(5));
  const auto t_report = Clock::now();
  const std::string text = recorder().text().to_string();
  std::this_thread::sleep_for(std::chrono::seconds(2));  // the loop while the disk is full
  const dds::LoopStats during = m.loopStats();
  const bool loop_enabled = p.health("controller").state() == msg::STATE_ENABLED;
  const Window w = obs.disarm();

  std::filesystem::remove(o.fill);
  const auto t_free = Clock::now();
  const bool back = dds::Monitor::waitUntil(
      [&] { return recorder().state() == msg::STATE_ENABLED; }, std::chrono::seconds(10));
  const double back_s = std::chrono::duration<double>(Clock::now() - t_free).count();

  r.detected = reported;
  r.detect_ms =
      reported ? std::chrono::duration<double, std::milli>(t_report - t_full).count() : -1;
  r.excursion_um = w.post_um;
  r.excursion_urad = w.post_urad;
  // Held: the loop kept running: the controller stayed ENABLED, no more braked drives while
  // the disk was full than in the 2 s before (within 5 % of the commands), the platform still.
  // The in-time share is in the note only: on a shared 2-core host it moves with the load of
  // other processes by more than a disk could (a stall must not decide the result).
  const double n = static_cast<double>(std::max<std::uint64_t>(during.commands, 1));
  r.held =
      loop_enabled &&
      static_cast<double>(w.brake_drives) <= static_cast<double>(base.brake_drives) + 0.05 * n &&
      w.post_um <= 1;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const LogCheck lc = checkRecording(o.hexapod_log, o.recording, "No space left on device");
  r.recorded = reported && lc.ok;
  r.recovered = back && lc.ok;
  return r.print(fmt::format(
      "filled {} KiB; recorder Health '{}'; loop in time {:.2f} % before, {:.2f} % while full "
      "({} / {} commands), controller {}, braked drives {} in the 2 s before, {} while full; "
      "detect_ms from the disk being full to the Health seen here; the recorder wrote again "
      "{:.1f} s after the space returned (a new segment, its retry interval); recording: {}",
      filled / 1024, text, 100 * frac(before), 100 * frac(during), during.in_time, during.commands,
      loop_enabled ? "ENABLED" : "not ENABLED", base.brake_drives, w.brake_drives, back_s,
      lc.what));
}

}  // namespace
}  // namespace hexapod::faultprobe

int main(int argc, char** argv) {
  using namespace hexapod;
  faultprobe::Options o;
  CLI::App app(
      "The measuring participant of tools/fault-net/run's scenarios (network faults between "
      "two namespaces, the recorder's disk filling); prints one JSON result as its last line.",
      "hexapod-fault-probe");
  cli::applyConventions(app);
  app.require_subcommand(1, 1);
  cli::addDomain(app, o.domain, "DDS domain id, 0-232")->required();
  app.add_option("--profile", o.profile, "Fast DDS XML profiles")->required()->type_name("FILE");
  app.add_option("--name", o.name, "Scenario name for the JSON result")->required();
  app.add_option("--recording", o.recording, "The recorder's output directory")->required();
  app.add_option("--hexapod-log", o.hexapod_log, "build/bin/hexapod-log")->required();
  app.fallthrough();
  CLI::App* net = app.add_subcommand("net", "Network fault while moving");
  net->add_option("--inject", o.inject, "Shell command that injects the fault")->required();
  net->add_option("--heal", o.heal, "Shell command that heals it")->required();
  cli::addQuantity(*net, "--speed", o.speed_mps, cli::Dimension::Length,
                   "The move's velocity limit (default 0.5 mm/s, tracking-like; 10 mm/s a slew)",
                   {1, 1e-5, 0.02, "mm"});
  cli::addQuantity(*net, "--move", o.move_m, cli::Dimension::Length,
                   "The move along z the fault interrupts (default 3 mm; it must outlast the "
                   "4 s of the measurement at --speed)",
                   {0, 0.1e-3, 20e-3, "mm"});
  CLI::App* disk = app.add_subcommand("disk", "Fill the recorder's filesystem while holding");
  disk->add_option("--fill", o.fill, "File to fill the recorder's filesystem with")->required();
  if (const auto rc = cli::parse(app, argc, argv)) return *rc;
  try {
    return net->parsed() ? faultprobe::runNet(o) : faultprobe::runDisk(o);
  } catch (const std::exception& e) {
    faultprobe::Result r{o.name, "realtime"};
    return r.print(std::string("not run: ") + e.what());
  }
}
