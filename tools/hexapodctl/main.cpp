// hexapodctl: the command-line client of the TCS interface (see --help, args.cpp, and the
// README's "Commanding the hexapod"). Sends one command, waits for its acknowledgements and
// turns the final one into the exit code.
#include "args.hpp"
#include "client.hpp"
#include "print.hpp"
#include "telescope_file.hpp"
#include "track_csv.hpp"

#include "hexapod/dds/signals.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <thread>

namespace hexapod::ctl {
namespace {

using Clock = std::chrono::steady_clock;
std::atomic<Client*> g_client{nullptr};
std::atomic<bool> g_interrupted{false};

Clock::time_point after(double s) {
  return Clock::now() +
         std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

msg::HexapodCommand commandFor(const Options& o) {
  msg::HexapodCommand c;
  switch (o.verb) {
    case Verb::Enable:
      c.kind(msg::CMD_ENABLE);
      break;
    case Verb::Disable:
      c.kind(msg::CMD_DISABLE);
      break;
    case Verb::Move:
      c.kind(o.relative ? msg::CMD_MOVE_RELATIVE : msg::CMD_MOVE_ABSOLUTE);
      c.target().translation_m(o.translation);
      c.target().rotation_rad(o.rotation);
      break;
    case Verb::Home:
      c.kind(msg::CMD_HOME);
      break;
    case Verb::Pivot:
      c.kind(msg::CMD_SET_PIVOT);
      c.pivot_m(o.pivot);
      break;
    case Verb::Limits: {
      c.kind(msg::CMD_SET_LIMITS);
      auto& l = c.limits();
      l.translation_velocity_mps(o.limits.velocity);
      l.translation_acceleration_mps2(o.limits.acceleration);
      l.translation_jerk_mps3(o.limits.jerk);
      l.rotation_velocity_radps(o.limits.rot_velocity);
      l.rotation_acceleration_radps2(o.limits.rot_acceleration);
      l.rotation_jerk_radps3(o.limits.rot_jerk);
      l.workspace_translation_m(o.limits.workspace);
      l.workspace_rotation_rad(o.limits.workspace_rotation);
      break;
    }
    case Verb::Track:
      c.kind(msg::CMD_TRACK);
      break;
    case Verb::Stop:
      c.kind(msg::CMD_STOP);
      break;
    case Verb::Abort:
      c.kind(msg::CMD_ABORT);
      break;
    case Verb::Clear:
      c.kind(msg::CMD_CLEAR_FAULT);
      break;
    case Verb::Compensation:
      // The field makes it a compensation switch whatever the kind; SET_LIMITS with every
      // limit 0 changes nothing on a planner that predates the field.
      c.kind(msg::CMD_SET_LIMITS);
      c.compensation(o.compensation_on ? msg::COMPENSATION_ON : msg::COMPENSATION_OFF);
      break;
    default:
      break;
  }
  c.send_time_ns(dds::wallNs());
  if (o.valid_for_s)  // 0 in the IDL means "no deadline", so --valid-for 0 is the send time itself
    c.valid_until_ns(c.send_time_ns() + static_cast<std::uint64_t>(*o.valid_for_s * 1e9));
  return c;
}

/// Prints one acknowledgement; returns the exit code when it is final (or ends the wait).
std::optional<int> report(const msg::CommandAck& a, const char* what, bool stop_at_accept) {
  const std::string reason = a.reason().to_string();
  const auto id = static_cast<unsigned long long>(a.command_id());
  switch (a.result()) {
    case msg::ACK_ACCEPTED:
      std::printf("hexapodctl: %s %llu: accepted: %s\n", what, id, formatPlan(a).c_str());
      std::fflush(stdout);
      if (stop_at_accept) return kExitCompleted;
      return std::nullopt;
    case msg::ACK_IN_PROGRESS:
      std::printf("hexapodctl: %s %llu: %s%s%s\n", what, id, resultName(a.result()),
                  reason.empty() ? "" : ": ", reason.c_str());
      std::fflush(stdout);
      if (stop_at_accept) return kExitCompleted;
      return std::nullopt;
    case msg::ACK_COMPLETED:
      std::printf("hexapodctl: %s %llu: completed\n", what, id);
      return kExitCompleted;
    case msg::ACK_REJECTED:
      std::fprintf(stderr, "hexapodctl: %s %llu: REJECTED: %s\n", what, id, reason.c_str());
      return kExitRejected;
    case msg::ACK_FAILED:
      std::fprintf(stderr, "hexapodctl: %s %llu: FAILED: %s\n", what, id, reason.c_str());
      return kExitFailed;
    case msg::ACK_UNAUTHORIZED:
      std::fprintf(stderr, "hexapodctl: %s %llu: UNAUTHORIZED (identity %s): %s\n", what, id,
                   a.identity().c_str(), reason.c_str());
      return kExitRejected;
  }
  std::fprintf(stderr, "hexapodctl: %s %llu: unknown acknowledgement %u\n", what, id,
               static_cast<unsigned>(a.result()));
  return kExitFailed;
}

int waitFinal(Client& c, std::uint64_t id, const char* what, Clock::time_point deadline,
              bool stop_at_accept, double timeout_s) {
  bool acked = false;
  // Once ACCEPTED, the wait wakes every kProgressPeriod to show how the motion goes.
  constexpr auto kProgressPeriod = std::chrono::milliseconds(100);
  std::optional<msg::CommandAck> accepted;
  Clock::time_point accepted_at;
  std::optional<msg::HexapodStatus> status;
  ProgressLine progress(isatty(fileno(stdout)) == 1);
  auto show = [&](const std::string& text) {
    std::fputs(text.c_str(), stdout);
    std::fflush(stdout);
  };
  while (true) {
    const auto wake = accepted ? std::min(deadline, Clock::now() + kProgressPeriod) : deadline;
    const auto a = c.nextAck(id, wake);
    if (!a && !g_interrupted && Clock::now() < deadline) {
      if (auto s = c.latestStatus(Clock::now())) status = std::move(s);
      const double elapsed = std::chrono::duration<double>(Clock::now() - accepted_at).count();
      const double now_s = std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
      show(progress.update(formatProgress(elapsed, *accepted, status ? &*status : nullptr), now_s,
                           dds::wallNs()));
      continue;
    }
    show(progress.finish());
    if (!a) {
      if (g_interrupted) {
        std::fprintf(stderr,
                     "hexapodctl: %s %llu: interrupted; the command goes on (hexapodctl stop stops "
                     "a move)\n",
                     what, static_cast<unsigned long long>(id));
        return kExitInterrupted;
      }
      std::fprintf(stderr, "hexapodctl: %s %llu: TIMED OUT after %.1f s %s\n", what,
                   static_cast<unsigned long long>(id), timeout_s,
                   acked ? "waiting for completion" : "without any acknowledgement");
      return kExitTimedOut;
    }
    acked = true;
    if (a->result() == msg::ACK_ACCEPTED) {
      accepted = *a;
      accepted_at = Clock::now();
    }
    if (const auto rc = report(*a, what, stop_at_accept)) return *rc;
  }
}

bool connect(Client& c, const Options& o) {
  if (c.waitPlanner(after(std::min(o.timeout_s, 10.0)))) return true;
  if (!g_interrupted)
    std::fprintf(
        stderr,
        "hexapodctl: no trajectory_planner answers on DDS domain %d (is the system running on that "
        "domain? hexapod-run prints its domain)\n",
        o.domain);
  return false;
}

int runStatus(Client& c, const Options& o) {
  if (!o.watch) {
    const auto s = c.latestStatus(after(o.timeout_s));
    if (!s) {
      std::fprintf(stderr,
                   "hexapodctl: no HexapodStatus within %.1f s on DDS domain %d (is "
                   "trajectory_planner running?)\n",
                   o.timeout_s, o.domain);
      return g_interrupted ? kExitInterrupted : kExitTimedOut;
    }
    std::fputs(o.json ? (statusJson(*s) + "\n").c_str() : formatStatus(*s, dds::wallNs()).c_str(),
               stdout);
    return kExitCompleted;
  }
  int n = 0;
  // Events published before now are the durable QoS's replay of the past: marked as such.
  const std::uint64_t watch_start_ns = dds::wallNs();
  while (!g_interrupted && (!o.count || n < *o.count)) {
    const auto s = c.nextStatus(after(o.timeout_s));
    if (!o.json)
      for (const auto& e : c.takeEvents())
        std::printf("%s\n", formatEvent(e, watch_start_ns).c_str());
    if (!s) {
      if (!g_interrupted) std::fprintf(stderr, "hexapodctl: no status for %.1f s\n", o.timeout_s);
      continue;
    }
    std::printf("%s\n", o.json ? statusJson(*s).c_str() : formatStatusLine(*s).c_str());
    std::fflush(stdout);
    ++n;
  }
  return kExitCompleted;  // Ctrl-C is how a watch ends
}

int runTrack(Client& c, const Options& o, const std::vector<TrackRow>& rows) {
  if (!connect(c, o)) return g_interrupted ? kExitInterrupted : kExitTimedOut;
  if (!c.waitTrackReader(after(std::min(o.timeout_s, 10.0)))) {
    std::fprintf(stderr, "hexapodctl: nobody reads hexapod/TrackTarget on DDS domain %d\n",
                 o.domain);
    return g_interrupted ? kExitInterrupted : kExitTimedOut;
  }
  msg::HexapodCommand cmd = commandFor(o);
  const std::uint64_t track_id = dds::wallNs();
  cmd.track_id(track_id);
  const auto id = c.send(cmd);
  // The planner takes samples of the active track only: start streaming once it is accepted.
  while (true) {
    const auto a = c.nextAck(id, after(std::min(o.timeout_s, 10.0)));
    if (!a) {
      std::fprintf(stderr, "hexapodctl: track %llu: TIMED OUT without any acknowledgement\n",
                   static_cast<unsigned long long>(id));
      return g_interrupted ? kExitInterrupted : kExitTimedOut;
    }
    if (const auto rc = report(*a, "track", false)) return *rc;
    if (a->result() == msg::ACK_ACCEPTED) break;
  }
  // Each sample leaves lead_s before its time, so it is there before the planner needs it.
  const std::uint64_t t0_ns = dds::wallNs() + static_cast<std::uint64_t>(o.lead_s * 1e9);
  const auto start = Clock::now();
  std::uint64_t seq = 0;
  for (const auto& r : rows) {
    std::this_thread::sleep_until(
        start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(r.t)));
    if (g_interrupted) {
      std::fprintf(stderr,
                   "hexapodctl: track %llu: interrupted after %llu samples; the planner stops when "
                   "the stream "
                   "times out\n",
                   static_cast<unsigned long long>(id), static_cast<unsigned long long>(seq));
      return kExitInterrupted;
    }
    while (const auto a = c.nextAck(id, Clock::now()))
      if (const auto rc = report(*a, "track", false)) return *rc;
    msg::TrackTarget t;
    t.track_id(track_id);
    t.seq(++seq);
    t.target_time_ns(t0_ns + static_cast<std::uint64_t>(r.t * 1e9));
    t.pose().translation_m(r.translation);
    t.pose().rotation_rad(r.rotation);
    c.sendTrack(t);
  }
  std::printf("hexapodctl: track %llu: %llu samples sent over %.2f s\n",
              static_cast<unsigned long long>(id), static_cast<unsigned long long>(seq),
              rows.back().t - rows.front().t);
  std::fflush(stdout);
  if (o.no_wait) return kExitCompleted;
  return waitFinal(c, id, "track", after(o.timeout_s), false, o.timeout_s);
}

/// `telescope play`: the keyframes interpolated at the rate on this process's steady clock from
/// the start, each sample stamped with the wall clock (header.source_time_ns) and a sequence.
int runTelescope(Client& c, const Options& o, const std::vector<TelescopeKeyframe>& frames) {
  const auto wait_until = after(std::min(o.timeout_s, 5.0));
  while (c.telescopeReaders() == 0 && Clock::now() < wait_until && !g_interrupted)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  if (c.telescopeReaders() == 0 && !g_interrupted)
    std::fprintf(stderr,
                 "hexapodctl: telescope: nobody reads %s on DDS domain %d yet; playing anyway "
                 "(the last state stays available to late joiners while this runs)\n",
                 dds::topic::kTelescopeState, o.domain);
  const double period = 1.0 / o.telescope_rate_hz;
  const double end = frames.back().t;
  // --clock sim: the keyframes on the simulator's clock from its time now.
  double sim_start = 0;
  if (o.telescope_sim_clock) {
    const auto deadline = after(std::min(o.timeout_s, 10.0));
    std::optional<double> t;
    while (!(t = c.simTime()) && Clock::now() < deadline && !g_interrupted)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (!t) {
      if (g_interrupted) return kExitInterrupted;
      std::fprintf(stderr,
                   "hexapodctl: telescope: --clock sim: no %s on DDS domain %d (is hexapod_sim "
                   "running there?)\n",
                   dds::topic::kSimSensorReadings, o.domain);
      return kExitTimedOut;
    }
    sim_start = *t;
  }
  std::printf(
      "hexapodctl: telescope: playing %zu keyframes over %.1f s at %g Hz on the %s clock%s\n",
      frames.size(), end, o.telescope_rate_hz, o.telescope_sim_clock ? "simulator's" : "wall",
      o.telescope_hold ? ", then holding" : "");
  std::fflush(stdout);
  constexpr double kDeg = 180.0 / M_PI;
  const auto start = Clock::now();
  // Waits until the play's clock reaches t (s from the start); false: interrupted, or the
  // simulator's clock stood still for the --timeout.
  auto waitFor = [&](double t) {
    if (!o.telescope_sim_clock) {
      std::this_thread::sleep_until(
          start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t)));
      return !g_interrupted.load();
    }
    double last = -1;
    auto moved = Clock::now();
    while (!g_interrupted) {
      const double now = c.simTime().value_or(sim_start) - sim_start;
      if (now >= t - 1e-9) return true;
      if (now > last) {
        last = now;
        moved = Clock::now();
      } else if (Clock::now() - moved > std::chrono::duration<double>(o.timeout_s)) {
        std::fprintf(stderr, "hexapodctl: telescope: the simulator's clock stopped at %.3f s\n",
                     now);
        return false;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    return false;
  };
  std::uint64_t seq = 0;
  bool exposing = frames.front().exposing;
  // The play's clock now (s from the start): a sample overdue by more than a period (this
  // process starved) is skipped, not sent late in a burst.
  auto clockNow = [&] {
    return o.telescope_sim_clock ? c.simTime().value_or(sim_start) - sim_start
                                 : std::chrono::duration<double>(Clock::now() - start).count();
  };
  bool sent_end = false;
  for (std::uint64_t k = 0;; ++k) {
    if (const double behind = clockNow() - static_cast<double>(k) * period; behind > period)
      k += static_cast<std::uint64_t>(std::floor(behind / period));
    double t = static_cast<double>(k) * period;
    if (t > end + 1e-9 && !o.telescope_hold) {
      if (sent_end) break;
      t = end;  // skipped past the end: the last keyframe still goes out
    }
    sent_end = t >= end - 1e-9;
    if (!waitFor(t)) {
      if (!g_interrupted) return kExitTimedOut;
      std::fprintf(stderr, "hexapodctl: telescope: interrupted at %.2f s after %llu samples\n", t,
                   static_cast<unsigned long long>(seq));
      return kExitInterrupted;
    }
    const TelescopeKeyframe f = telescopeAt(frames, t);
    msg::TelescopeState s;
    s.header().source_time_ns(dds::wallNs());
    s.header().source_seq(++seq);
    s.elevation_rad(f.elevation);
    s.azimuth_rad(f.azimuth);
    s.ambient_temperature_k(f.ambient_temperature);
    s.structure_temperature_k(f.structure_temperature);
    s.has_part_temperatures(false);
    s.exposing(f.exposing);
    c.sendTelescope(s);
    if (f.exposing != exposing ||
        k % static_cast<std::uint64_t>(std::max(1.0, std::round(10 * o.telescope_rate_hz))) == 0) {
      exposing = f.exposing;
      std::printf("hexapodctl: telescope: t %.1f s elevation %.3f deg structure %.3f K%s\n", t,
                  f.elevation * kDeg, f.structure_temperature, f.exposing ? " EXPOSING" : "");
      std::fflush(stdout);
    }
  }
  std::printf("hexapodctl: telescope: %llu samples sent over %.2f s\n",
              static_cast<unsigned long long>(seq), end);
  std::fflush(stdout);
  return kExitCompleted;
}

int runFault(Client& c, const Options& o) {
  msg::SimFault f;
  f.command_id(dds::wallNs());
  f.header().source_seq(1);
  f.kind(o.fault.kind);
  f.channel(o.fault.channel);
  f.value(o.fault.value);
  const std::string what =
      f.channel() == 6 ? faultText(o.fault) + " (every channel)" : faultText(o.fault);
  switch (c.sendFault(f, after(o.timeout_s))) {
    case Client::FaultResult::Delivered:
      std::printf(
          "hexapodctl: fault %llu: %s: delivered to hexapod_sim (its log says what it did)\n",
          static_cast<unsigned long long>(f.command_id()), what.c_str());
      return kExitCompleted;
    case Client::FaultResult::NoReader:
      if (g_interrupted) return kExitInterrupted;
      std::fprintf(stderr,
                   "hexapodctl: nobody reads %s on DDS domain %d within %.1f s (is hexapod_sim "
                   "running there? only the simulator takes faults)\n",
                   dds::topic::kSimFault, o.domain, o.timeout_s);
      return kExitDds;
    case Client::FaultResult::NotAcknowledged:
      break;
  }
  std::fprintf(stderr,
               "hexapodctl: fault %llu: %s: sent, but %s did not acknowledge it in %.1f s\n",
               static_cast<unsigned long long>(f.command_id()), what.c_str(), dds::topic::kSimFault,
               o.timeout_s);
  return kExitTimedOut;
}

int run(int argc, char** argv) {
  Options o;
  if (const auto rc = parseArgs(std::vector<std::string>(argv + 1, argv + argc),
                                std::getenv("HEXAPOD_DOMAIN"), o))
    return *rc;
  std::vector<TrackRow> rows;
  std::vector<TelescopeKeyframe> frames;
  try {
    // A bad file is found before anything is sent.
    if (o.verb == Verb::Track) rows = readTrackCsv(o.track_file);
    if (o.verb == Verb::Telescope) frames = readTelescopeCsv(o.telescope_file);
  } catch (const TrackFileError& e) {
    std::fprintf(stderr, "hexapodctl: %s\n", e.what());
    return kExitUsage;
  } catch (const TelescopeFileError& e) {
    std::fprintf(stderr, "hexapodctl: %s\n", e.what());
    return kExitUsage;
  }
  if (o.sender.empty()) {
    char host[256] = {};
    gethostname(host, sizeof host - 1);
    o.sender = defaultSender(host, static_cast<long>(getpid()));
  }
  dds::blockStopSignals();
  dds::onStopSignal([] {
    g_interrupted = true;
    if (Client* c = g_client.load()) c->interrupt();
  });

  std::unique_ptr<Client> client;
  try {
    std::optional<security::IdentityFiles> identity;
    const char* env_security = std::getenv("HEXAPOD_SECURITY");
    const std::string dir = !o.security.empty() ? o.security : env_security ? env_security : "";
    const bool fault = o.verb == Verb::Fault;
    if (!dir.empty())
      identity = security::identityFiles(dir, !o.identity.empty() ? o.identity
                                              : fault             ? "injector"
                                                                  : "operator");
    client = std::make_unique<Client>(
        o.domain, o.profile.empty() ? defaultProfile() : o.profile, o.sender, std::move(identity),
        fault ? Client::Endpoints::FaultOnly : Client::Endpoints::Tcs);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexapodctl: DDS setup failed: %s\n", e.what());
    return kExitDds;
  }
  g_client = client.get();
  if (g_interrupted) client->interrupt();
  int rc = kExitFailed;
  try {
    if (o.verb == Verb::Status) {
      rc = runStatus(*client, o);
    } else if (o.verb == Verb::Track) {
      rc = runTrack(*client, o, rows);
    } else if (o.verb == Verb::Fault) {
      rc = runFault(*client, o);
    } else if (o.verb == Verb::Telescope) {
      rc = runTelescope(*client, o, frames);
    } else if (!connect(*client, o)) {
      rc = g_interrupted ? kExitInterrupted : kExitTimedOut;
    } else {
      msg::HexapodCommand cmd = commandFor(o);
      const auto id = client->send(cmd);
      rc = waitFinal(*client, id, toString(o.verb), after(o.timeout_s), o.no_wait, o.timeout_s);
    }
  } catch (const dds::DdsError& e) {
    std::fprintf(stderr, "hexapodctl: %s\n", e.what());
    rc = kExitDds;
  }
  g_client = nullptr;
  std::fflush(stdout);
  return rc;
}

}  // namespace
}  // namespace hexapod::ctl

int main(int argc, char** argv) { return hexapod::ctl::run(argc, argv); }
