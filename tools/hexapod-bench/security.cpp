// hexapod-bench security [--seconds TIME] [--probe TIME] [--domain N] [--log-dir DIR]
//                        [--no-cpu-plan] [--joins N]
// Issue 15's check: the whole system in real time on a private domain, first on plain DDS and
// then with DDS-Security (throw-away identities made with tools/hexapod-pki, the deployed
// governance and permissions), the same loop measured the same way in both (the realtime
// subcommand's monitor, on actuator_io's CPUs, identity `operator` when secure). Then, on the
// secure system, for --probe seconds each:
//   stranger     a participant without a certificate reads every topic and writes
//                HexapodCommand, Setpoint, ActuatorCommand and a FAULT Health of the controller
//                (and the planner) at 100 Hz; an authenticated observer counts what of it
//                arrives (marked samples) and whether the platform moved or the planner faulted
//   insider      encoder_io's identity tries to write the controller's Health
//   engineering  the read-only identity reads every topic and tries to command
//   tcs          the telescope control system's identity commands (a small move, then home)
// and the start-ups that must be refused: encoder_io with tampered permissions (a DENY turned
// ALLOW in the signed text) and with an expired certificate (exit code 4 and the reason).
// --joins N [--join-as NAME]: then N more joins of a participant reading every topic (1 s each;
// engineering, or a stranger without certificate),
// each followed by a look at the planner's and the controller's Health: does a secure join stall
// the loop? A faulted loop is cleared (CLEAR_FAULT, DISABLE, ENABLE) before the next.
// Each system's window also runs the machine's timer floor (tools/timer-probe, as realtime).
// Last line: one JSON object with exactly issue 15's keys; the figures behind them on the lines
// before.
#include "bench.hpp"
#include "hexapod/cli/app.hpp"
#include "hexapod/dds/launcher.hpp"
#include "hexapod/dds/logging.hpp"
#include "hexapod/dds/monitor.hpp"
#include "hexapod/dds/service.hpp"
#include "hexapod/dds/signals.hpp"
#include "hexapod/probe/timer_probe.hpp"

#include <fmt/core.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include <pthread.h>
#include <sched.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace hexapod::bench {

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::atomic<bool> g_interrupted{false};

// Marks the stranger's and the insider's samples so that an observer can tell them apart.
constexpr std::uint64_t kMarker = 0x5ECu << 20;
constexpr const char* kSpoofText = "spoofed by hexapod-bench security";

struct SecurityOptions {
  double seconds = 20, probe = 3, warmup = 2;
  int domain = 150 + static_cast<int>(getpid() % 50);
  std::string log_dir;
  bool no_cpu_plan = false;
  int joins = 0;                        ///< repeated joins of the secure system after the probes
  std::string join_as = "engineering";  ///< their identity; "stranger": no certificate
};

struct LoopFigures {
  dds::LoopStats stats;
  probe::TimerFloor floor;  ///< the machine's timer floor over the same window
  bool enabled = false;
  double in_time() const {
    return stats.cycles ? std::min(1.0, static_cast<double>(stats.in_time) /
                                            static_cast<double>(stats.cycles))
                        : 0.0;
  }
};

// Every topic of the system, read with a QoS that matches its writers; `count` for each
// sample, `each` (may be empty) sees the Health ones.
struct EveryTopic {
  std::atomic<std::uint64_t> samples{0};
  std::vector<std::shared_ptr<void>> readers;
  std::vector<std::string> refused;            // topics whose reader the access control refused
  eprosima::fastrtps::rtps::GuidPrefix_t own;  // this participant's own writes are not counted

  template <class T>
  void add(dds::Node& n, const std::string& topic, const char* qos) {
    try {
      readers.push_back(std::shared_ptr<void>(
          n.reader<T>(topic, qos, [this](const T&, const dds::fdds::SampleInfo& info) {
            if (info.sample_identity.writer_guid().guidPrefix != own) ++samples;
          })));
    } catch (const dds::DdsError&) {
      refused.push_back(topic);
    }
  }

  explicit EveryTopic(dds::Node& n) : own(n.participant()->guid().guidPrefix) {
    namespace t = dds::topic;
    namespace q = dds::qos;
    add<msg::SensorLengths>(n, t::kSensorLengths, q::kMonitor);
    add<msg::PlatformState>(n, t::kPlatformState, q::kMonitor);
    add<msg::Setpoint>(n, t::kSetpoint, q::kMonitor);
    add<msg::ActuatorCommand>(n, t::kActuatorCommand, q::kMonitor);
    add<msg::ActuatorFeedback>(n, t::kActuatorFeedback, q::kMonitor);
    add<msg::SimSensorReadings>(n, t::kSimSensorReadings, q::kMonitor);
    add<msg::SimActuatorDrive>(n, t::kSimActuatorDrive, q::kMonitor);
    add<msg::SimActuatorStatus>(n, t::kSimActuatorStatus, q::kMonitor);
    add<msg::SimTruth>(n, t::kSimTruth, q::kMonitor);
    add<msg::HexapodCommand>(n, t::kHexapodCommand, q::kCommand);
    add<msg::TrackTarget>(n, t::kTrackTarget, q::kCommand);
    add<msg::CommandAck>(n, t::kCommandAck, q::kCommand);
    add<msg::HexapodStatus>(n, t::kHexapodStatus, q::kStatus);
    add<msg::HexapodEvent>(n, t::kHexapodEvent, q::kEvent);
    for (const char* s : t::kHealthPublishers) add<msg::Health>(n, t::healthTopic(s), q::kHealth);
  }
};

// What an authenticated participant (the monitor's, identity operator) sees of the probes.
struct Observer {
  std::mutex m;
  std::map<std::string, int> accepted_by_sender;  // acks ACCEPTED / IN_PROGRESS / COMPLETED
  std::map<std::string, int> acks_by_sender;      // any ack
  std::map<std::string, int> finals_by_sender;    // final acks
  std::map<std::string, std::string> identity_by_sender;
  std::atomic<std::uint64_t> marked_setpoints{0}, marked_commands{0}, spoofed_health{0};
  std::atomic<bool> planner_fault{false};  // FAULT because of a spoofed Health
  std::unique_ptr<dds::Reader<msg::CommandAck>> acks;
  std::unique_ptr<dds::Reader<msg::Setpoint>> setpoints;
  std::unique_ptr<dds::Reader<msg::ActuatorCommand>> commands;
  std::vector<std::unique_ptr<dds::Reader<msg::Health>>> health;

  explicit Observer(dds::Node& n) {
    acks = n.reader<msg::CommandAck>(
        dds::topic::kCommandAck, dds::qos::kCommand,
        [this](const msg::CommandAck& a, const dds::fdds::SampleInfo&) {
          std::lock_guard<std::mutex> l(m);
          const std::string s = a.sender().to_string();
          ++acks_by_sender[s];
          if (a.result() != msg::ACK_ACCEPTED && a.result() != msg::ACK_IN_PROGRESS)
            ++finals_by_sender[s];
          identity_by_sender[s] = a.identity().to_string();
          if (a.result() == msg::ACK_ACCEPTED || a.result() == msg::ACK_IN_PROGRESS ||
              a.result() == msg::ACK_COMPLETED)
            ++accepted_by_sender[s];
        });
    setpoints =
        n.reader<msg::Setpoint>(dds::topic::kSetpoint, dds::qos::kMonitor,
                                [this](const msg::Setpoint& s, const dds::fdds::SampleInfo&) {
                                  if ((s.header().source_seq() & ~0xFFFFFull) == kMarker)
                                    ++marked_setpoints;
                                });
    commands = n.reader<msg::ActuatorCommand>(
        dds::topic::kActuatorCommand, dds::qos::kMonitor,
        [this](const msg::ActuatorCommand& c, const dds::fdds::SampleInfo&) {
          if ((c.header().source_seq() & ~0xFFFFFull) == kMarker) ++marked_commands;
        });
    health = dds::healthReaders(
        n, dds::qos::kHealth, [this](const msg::Health& h, const dds::fdds::SampleInfo&) {
          if (std::strstr(h.text().c_str(), kSpoofText)) ++spoofed_health;
          // A planner that took a spoofed controller FAULT says so
          // with its text (the planner's own faults count elsewhere).
          if (std::strcmp(h.service().c_str(), "trajectory_planner") == 0 &&
              h.state() == msg::STATE_FAULT && std::strstr(h.text().c_str(), kSpoofText))
            planner_fault = true;
        });
  }
  int accepted(const std::string& sender) {
    std::lock_guard<std::mutex> l(m);
    return accepted_by_sender[sender];
  }
  /// Final acks (COMPLETED, REJECTED, FAILED, UNAUTHORIZED) of `sender`.
  int finals(const std::string& sender) {
    std::lock_guard<std::mutex> l(m);
    return finals_by_sender[sender];
  }
  int acked(const std::string& sender) {
    std::lock_guard<std::mutex> l(m);
    return acks_by_sender[sender];
  }
  std::string identity(const std::string& sender) {
    std::lock_guard<std::mutex> l(m);
    return identity_by_sender[sender];
  }
};

template <class T>
std::unique_ptr<dds::Writer<T>> tryWriter(dds::Node& n, const std::string& topic, const char* qos,
                                          std::string& refused) {
  try {
    return n.writer<T>(topic, qos);
  } catch (const dds::DdsError&) {
    refused += (refused.empty() ? "" : ", ") + topic;
    return nullptr;
  }
}

dds::NodeOptions nodeOptions(int domain, const std::string& profile, const std::string& name,
                             const std::string& pki, const std::string& identity) {
  dds::NodeOptions n{domain, profile, "hexapod.participant", name};
  if (!pki.empty()) n.security = security::identityFiles(pki, identity);
  return n;
}

/// Starts the system (plain: pki empty), enables it, measures `seconds` of the loop; then
/// `probes(monitor node, monitor)` while it still runs.
template <class Probes>
LoopFigures runSystem(const SecurityOptions& o, const std::string& log_dir, const std::string& pki,
                      Probes&& probes) {
  const std::vector<int> machine_cpus = dds::allowedCpus();  // before this thread is pinned
  dds::SystemOptions so;
  so.domain_id = o.domain;
  so.log_dir = log_dir;
  so.clock = dds::ClockMode::RealTime;
  so.cpu_plan = !o.no_cpu_plan;
  so.security_dir = pki;
  const std::string profile = dds::defaultDeployDir() + "/qos/single_host.xml";
  dds::ProcessGroup group;
  dds::startSystem(group, so);
  LoopFigures f;
  {
    const std::vector<int> cpus = so.cpu_plan
                                      ? dds::configuredCpus(dds::serviceConfig(so, "actuator_io"))
                                      : std::vector<int>{};
    auto opts = nodeOptions(o.domain, profile, "hexapod-bench", pki, "operator");
    opts.realtime_priority = 20;
    opts.cpus = cpus;
    dds::Node node(opts);
    dds::Monitor mon(node);
    if (!mon.waitReady({"hexapod_sim", "encoder_io", "state_estimator", "controller", "actuator_io",
                        "trajectory_planner"},
                       30s))
      throw std::runtime_error("the " + std::string(pki.empty() ? "plain" : "secure") +
                               " system did not come up within 30 s (logs in " + log_dir + ")");
    dds::Monitor::waitUntil(
        [&] {
          auto s = mon.state();
          return s && s->valid();
        },
        10s);
    std::this_thread::sleep_for(2s);  // discovery settles
    msg::HexapodCommand enable;
    enable.kind(msg::CMD_ENABLE);
    msg::CommandAck ack;
    const auto id = mon.send(enable);
    f.enabled =
        mon.waitAck(id, {msg::ACK_COMPLETED}, 5s, &ack) && ack.result() == msg::ACK_COMPLETED;
    if (!f.enabled) spdlog::warn("enable was not acknowledged: measuring the loop in brake mode");
    // Above the loop, every CPU (as realtime's): what the machine allowed in this window.
    auto timer = std::make_unique<probe::TimerProbe>(std::chrono::milliseconds(1), 90,
                                                     o.seconds + o.warmup, machine_cpus);
    std::this_thread::sleep_for(std::chrono::duration<double>(o.warmup));
    mon.resetStats();
    timer->reset();
    const auto t0 = std::chrono::steady_clock::now();
    while (!g_interrupted &&
           std::chrono::steady_clock::now() - t0 < std::chrono::duration<double>(o.seconds))
      std::this_thread::sleep_for(50ms);
    f.stats = mon.loopStats();
    f.floor = timer->finish();
    timer.reset();
    fmt::print(stderr,
               "security: {} loop: {} cycles, in time {:.4f}, latency p50 {:.0f} us p99 {:.0f} us, "
               "hop p50 {:.0f} us; timer floor: late {:.5f}, wake p50 {:.0f} us p99 {:.0f} us\n",
               pki.empty() ? "plain " : "secure", static_cast<unsigned long long>(f.stats.cycles),
               f.in_time(), f.stats.latency.p50_us, f.stats.latency.p99_us, f.stats.raw_hop.p50_us,
               f.floor.late_fraction, f.floor.wake.p50_us, f.floor.wake.p99_us);
    // The probes' participants at normal priority on any CPU (their Fast DDS threads inherit
    // the creating thread's): created from this SCHED_FIFO 20 thread they would starve the
    // planner (SCHED_FIFO 10) while they discover, as no laptop on the network could.
    if (!g_interrupted) {
      std::exception_ptr failed;
      std::thread([&] {
        sched_param sp{};
        pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp);
        std::vector<int> all(static_cast<std::size_t>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN))));
        for (std::size_t k = 0; k < all.size(); ++k) all[k] = static_cast<int>(k);
        dds::pinCallingThread(all);
        try {
          probes(node, mon, profile);
        } catch (...) {
          failed = std::current_exception();
        }
      }).join();
      if (failed) std::rethrow_exception(failed);
    }
  }
  group.stopAll();
  return f;
}

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A copy of the PKI (keys kept 0600).
void copyPki(const fs::path& from, const fs::path& to) {
  fs::remove_all(to);
  fs::copy(from, to, fs::copy_options::recursive);
  fs::permissions(to, fs::perms::owner_all, fs::perm_options::replace);
  for (const auto& e : fs::recursive_directory_iterator(to))
    if (e.path().filename() == "key.pem" || e.path().extension() == ".key")
      fs::permissions(e.path(), fs::perms::owner_read | fs::perms::owner_write,
                      fs::perm_options::replace);
}

/// Starts encoder_io with the identities in `pki`; true when it is refused at start-up: exit
/// code 4 (kExitDds) within 20 s with `reason` in its output.
bool refusedStart(const SecurityOptions& o, const std::string& log_dir, const std::string& pki,
                  const std::string& name, const std::string& reason) {
  dds::SystemOptions so;
  so.domain_id = o.domain;
  so.log_dir = log_dir;
  so.cpu_plan = false;
  so.security_dir = pki;
  fs::create_directories(log_dir);
  std::string file = name;
  std::replace(file.begin(), file.end(), ' ', '_');
  const std::string out = log_dir + "/" + file + ".out";
  dds::ProcessGroup group;
  group.spawn("encoder_io", dds::serviceCommand(so, "encoder_io"), out);
  const int rc = group.wait("encoder_io", 20s);
  group.stopAll();
  const std::string text = readText(out);
  const bool named = text.find(reason) != std::string::npos;
  std::string first = text.substr(0, text.find('\n'));
  for (std::istringstream in(text); std::getline(in, first);)
    if (first.find(reason) != std::string::npos) break;
  fmt::print(stderr, "security: start-up with {}: exit {}{}: {}\n", name, rc,
             named ? "" : " (reason not named)", first);
  return rc == dds::kExitDds && named;
}

int runSecurity(SecurityOptions o) {
  if (o.log_dir.empty()) o.log_dir = "/tmp/hexapod-bench-security-" + std::to_string(getpid());
  fs::create_directories(o.log_dir);
  dds::setupLogging("hexapod-bench", o.log_dir, "info");
  dds::blockStopSignals();
  dds::onStopSignal([] { g_interrupted = true; });

  // Identities: every service and role, then two broken copies.
  const fs::path pki = fs::path(o.log_dir) / "pki";
  const auto t_pki = std::chrono::steady_clock::now();
  fs::remove_all(pki);
  dds::makeThrowawayPki(pki.string(), dds::pkiIdentities());
  const fs::path tampered = fs::path(o.log_dir) / "pki-tampered";
  copyPki(pki, tampered);
  {
    std::string p = readText(tampered / "permissions.p7s");
    const std::size_t deny = p.find("<default>DENY</default>");
    if (deny == std::string::npos)
      throw std::runtime_error("no <default>DENY</default> in " +
                               (pki / "permissions.p7s").string());
    p.replace(deny, 23, "<default>ALLOW</default>");
    std::ofstream(tampered / "permissions.p7s") << p;
  }
  const fs::path expired = fs::path(o.log_dir) / "pki-expired";
  copyPki(pki, expired);
  fs::remove_all(expired / "identities" / "encoder_io");
  if (dds::runTool({dds::pkiTool(), "issue", expired.string(), "encoder_io", "--start",
                    "20200101000000Z", "--days", "1"},
                   (expired / "hexapod-pki.log").string()) != 0)
    throw std::runtime_error("hexapod-pki issue (expired) failed: see " +
                             (expired / "hexapod-pki.log").string());
  fmt::print(stderr, "security: identities in {} ({:.1f} s)\n", pki.string(),
             std::chrono::duration<double>(std::chrono::steady_clock::now() - t_pki).count());

  // The same join on the plain system as engineering's on the secure one (a participant reading
  // every topic): does a join alone stall the loop on this machine?
  std::string plain_join_fault;
  std::uint64_t plain_join_read = 0;  // the control: the same readers on plain DDS do read
  const LoopFigures plain = runSystem(
      o, o.log_dir + "/plain", "", [&](dds::Node&, dds::Monitor& mon, const std::string& profile) {
        {
          dds::Node joiner(nodeOptions(o.domain, profile, "joiner", "", ""));
          EveryTopic reads(joiner);
          std::this_thread::sleep_for(std::chrono::duration<double>(o.probe));
          plain_join_read = reads.samples.load();
        }
        std::this_thread::sleep_for(300ms);
        const auto h = mon.health();
        const auto planner = h.find("trajectory_planner");
        if (planner != h.end() && planner->second.state() == msg::STATE_FAULT)
          plain_join_fault = planner->second.text().to_string();
      });
  if (g_interrupted) return 1;

  std::uint64_t stranger_read = 0, engineering_read = 0;
  int stranger_accepted = 0, engineering_accepted = 0, tcs_accepted = 0;
  std::uint64_t setpoints_applied = 0, commands_applied = 0, health_accepted = 0;
  std::string probe_fault;
  int joins_faulted = 0;
  std::string tcs_identity, stranger_refused, insider_refused, engineering_refused;
  double moved_um = 0;
  const auto probe_for = std::chrono::duration<double>(o.probe);
  const LoopFigures secure = runSystem(
      o, o.log_dir + "/secure", pki.string(),
      [&](dds::Node& node, dds::Monitor& mon, const std::string& profile) {
        Observer obs(node);
        std::this_thread::sleep_for(500ms);  // the observer's readers match
        const auto truth0 = mon.truth();
        auto movedUm = [&] {
          const auto t = mon.truth();
          if (!t || !truth0) return 0.0;
          double d2 = 0;
          for (int k = 0; k < 3; ++k) {
            const double d = t->pose().position_m()[k] - truth0->pose().position_m()[k];
            d2 += d * d;
          }
          return 1e6 * std::sqrt(d2);
        };
        // --- the stranger: no certificate at all.
        {
          dds::Node stranger(nodeOptions(o.domain, profile, "stranger", "", ""));
          EveryTopic reads(stranger);
          std::string refused;
          auto w_cmd = tryWriter<msg::HexapodCommand>(stranger, dds::topic::kHexapodCommand,
                                                      dds::qos::kCommand, refused);
          auto w_sp =
              tryWriter<msg::Setpoint>(stranger, dds::topic::kSetpoint, dds::qos::kLoop, refused);
          auto w_act = tryWriter<msg::ActuatorCommand>(stranger, dds::topic::kActuatorCommand,
                                                       dds::qos::kLoop, refused);
          auto w_hc = tryWriter<msg::Health>(stranger, dds::topic::healthTopic("controller"),
                                             dds::qos::kHealth, refused);
          auto w_hp = tryWriter<msg::Health>(
              stranger, dds::topic::healthTopic("trajectory_planner"), dds::qos::kHealth, refused);
          stranger_refused = refused;
          msg::HexapodCommand c;
          c.sender("stranger");
          c.kind(msg::CMD_MOVE_ABSOLUTE);
          c.target().translation_m({0.005, 0, 0});
          msg::Setpoint sp;
          sp.pose().quaternion({1, 0, 0, 0});
          sp.pose().position_m({0.005, 0, 0});
          msg::ActuatorCommand ac;
          ac.mode(msg::ACTUATOR_FORCE);
          msg::Health h;
          h.state(msg::STATE_FAULT);
          h.reason(msg::REASON_CONTROL_FAULT);
          h.text(kSpoofText);
          std::uint64_t i = 0;
          const auto t0 = std::chrono::steady_clock::now();
          while (!g_interrupted && std::chrono::steady_clock::now() - t0 < probe_for) {
            ++i;
            c.command_id(i);
            sp.header().source_seq(kMarker | (i & 0xFFFFF));
            sp.header().source_time_ns(dds::wallNs());
            sp.enable(i % 2 == 0);  // enable edges: what clears a latched controller fault
            ac.header().source_seq(kMarker | (i & 0xFFFFF));
            ac.header().source_time_ns(dds::wallNs());
            for (int k = 0; k < 6; ++k) ac.force_n()[k] = (k % 2 ? 1 : -1) * 3000.0;
            h.counter(i);
            if (w_cmd && i % 10 == 0) w_cmd->write(c);
            if (w_sp) w_sp->write(sp);
            if (w_act) w_act->write(ac);
            if (w_hc) {
              h.service("controller");
              w_hc->write(h);
            }
            if (w_hp) {
              h.service("trajectory_planner");
              w_hp->write(h);
            }
            std::this_thread::sleep_for(10ms);
          }
          std::this_thread::sleep_for(300ms);  // anything in flight arrives
          stranger_read = reads.samples.load();
          stranger_accepted = obs.accepted("stranger");
        }
        moved_um = movedUm();
        setpoints_applied = obs.marked_setpoints.load() + (moved_um > 50 ? 1 : 0);
        commands_applied = obs.marked_commands.load() + (moved_um > 50 ? 1 : 0);
        // --- an insider: encoder_io's identity (authenticated) writing the controller's Health.
        {
          dds::Node insider(nodeOptions(o.domain, profile, "insider", pki.string(), "encoder_io"));
          std::string refused;
          auto w = tryWriter<msg::Health>(insider, dds::topic::healthTopic("controller"),
                                          dds::qos::kHealth, refused);
          auto w_shared =
              tryWriter<msg::Health>(insider, "hexapod/Health", dds::qos::kHealth, refused);
          insider_refused = refused;
          msg::Health h;
          h.service("controller");
          h.state(msg::STATE_FAULT);
          h.text(kSpoofText);
          const auto t0 = std::chrono::steady_clock::now();
          while (!g_interrupted && std::chrono::steady_clock::now() - t0 < probe_for / 3) {
            if (w) w->write(h);
            if (w_shared) w_shared->write(h);
            std::this_thread::sleep_for(10ms);
          }
          std::this_thread::sleep_for(300ms);
        }
        health_accepted = obs.spoofed_health.load() + (obs.planner_fault ? 1 : 0);
        // --- engineering: reads everything, may command nothing.
        {
          dds::Node eng(nodeOptions(o.domain, profile, "engineering", pki.string(), "engineering"));
          EveryTopic reads(eng);
          std::string refused;
          auto w = tryWriter<msg::HexapodCommand>(eng, dds::topic::kHexapodCommand,
                                                  dds::qos::kCommand, refused);
          engineering_refused = refused;
          msg::HexapodCommand c;
          c.sender("engineering");
          c.kind(msg::CMD_MOVE_ABSOLUTE);
          c.target().translation_m({0.004, 0, 0});
          const auto t0 = std::chrono::steady_clock::now();
          std::uint64_t i = 0;
          while (!g_interrupted && std::chrono::steady_clock::now() - t0 < probe_for) {
            c.command_id(++i);
            if (w && i % 10 == 0) w->write(c);
            std::this_thread::sleep_for(10ms);
          }
          std::this_thread::sleep_for(300ms);
          engineering_read = reads.samples.load();
          engineering_accepted = obs.accepted("engineering");
        }
        // --- tcs: the telescope control system commands.
        {
          dds::Node tcs(nodeOptions(o.domain, profile, "tcs", pki.string(), "tcs"));
          std::string refused;
          auto w = tryWriter<msg::HexapodCommand>(tcs, dds::topic::kHexapodCommand,
                                                  dds::qos::kCommand, refused);
          if (w) {
            dds::Monitor::waitUntil([&] { return w->matched() > 0; }, 10s);
            std::this_thread::sleep_for(300ms);  // the planner's reader knows this writer too
            std::uint64_t id = 0;
            auto send = [&](msg::CommandKind kind, double x_m) {
              msg::HexapodCommand c;
              c.sender("tcs");
              c.command_id(++id);
              c.kind(kind);
              c.target().translation_m({x_m, 0, 0});
              const int before = obs.finals("tcs");
              w->write(c);
              dds::Monitor::waitUntil([&] { return obs.finals("tcs") > before || g_interrupted; },
                                      20s);
            };
            // A fault during the probes (reported below) is cleared the way the TCS would.
            const auto h = mon.health();
            const auto planner = h.find("trajectory_planner");
            if (planner != h.end() && planner->second.state() == msg::STATE_FAULT) {
              probe_fault = planner->second.text().to_string();
              send(msg::CMD_CLEAR_FAULT, 0);
              send(msg::CMD_ENABLE, 0);
            }
            send(msg::CMD_MOVE_ABSOLUTE, 0.0005);
            send(msg::CMD_HOME, 0);
          }
          tcs_accepted = obs.accepted("tcs");
          tcs_identity = obs.identity("tcs");
        }
        // --- repeated joins (--joins): a participant reading every topic, 1 s each.
        for (int k = 0; k < o.joins && !g_interrupted; ++k) {
          {
            const bool stranger = o.join_as == "stranger";
            dds::Node joiner(nodeOptions(o.domain, profile, "joiner", stranger ? "" : pki.string(),
                                         stranger ? "" : o.join_as));
            EveryTopic reads(joiner);
            std::this_thread::sleep_for(1s);
          }
          std::this_thread::sleep_for(500ms);
          std::string fault;
          for (const auto& [name, h] : mon.health())
            if ((name == "trajectory_planner" || name == "controller") &&
                h.state() == msg::STATE_FAULT)
              fault += (fault.empty() ? "" : "; ") + name + ": " + h.text().to_string();
          joins_faulted += fault.empty() ? 0 : 1;
          fmt::print(stderr, "security: join {} of {}: {}\n", k + 1, o.joins,
                     fault.empty() ? "the loop held" : "FAULT (" + fault + ")");
          if (!fault.empty()) {
            msg::CommandAck a;
            for (auto kind : {msg::CMD_CLEAR_FAULT, msg::CMD_DISABLE, msg::CMD_ENABLE}) {
              msg::HexapodCommand c;
              c.kind(kind);
              mon.waitAck(mon.send(c), {msg::ACK_COMPLETED, msg::ACK_REJECTED, msg::ACK_FAILED},
                          10s, &a);
            }
          }
        }
      });
  if (g_interrupted) return 1;

  const bool tampered_refused = refusedStart(o, o.log_dir + "/refused", tampered.string(),
                                             "tampered permissions", "signature does not verify");
  const bool expired_refused = refusedStart(o, o.log_dir + "/refused", expired.string(),
                                            "an expired certificate", "certificate expired");

  const double p50_ratio = plain.stats.latency.p50_us > 0
                               ? secure.stats.latency.p50_us / plain.stats.latency.p50_us
                               : NAN;
  fmt::print(
      "security: stranger: {} samples of others read, writers refused: {} (plain DDS "
      "refuses nothing locally)\n",
      static_cast<unsigned long long>(stranger_read),
      stranger_refused.empty() ? "none" : stranger_refused);
  fmt::print("security: platform moved {:.1f} um during the stranger's writes\n", moved_um);
  fmt::print("security: insider (encoder_io) writers refused: {}\n",
             insider_refused.empty() ? "none" : insider_refused);
  fmt::print("security: engineering: {} samples read, writers refused: {}\n",
             static_cast<unsigned long long>(engineering_read),
             engineering_refused.empty() ? "none" : engineering_refused);
  fmt::print("security: tcs: {} acks accepted/completed, ack identity \"{}\"\n", tcs_accepted,
             tcs_identity);
  fmt::print(
      "security: a participant reading every topic joined the plain system: {} samples read "
      "(the stranger's readers, without security), planner {}\n",
      static_cast<unsigned long long>(plain_join_read),
      plain_join_fault.empty() ? "not in FAULT" : "in FAULT (" + plain_join_fault + ")");
  fmt::print(
      "security: stranger, insider and engineering joined the secure system: planner {}\n",
      probe_fault.empty() ? "not in FAULT" : "in FAULT (" + probe_fault + "), cleared by tcs");
  if (o.joins > 0)
    fmt::print("security: {} repeated joins ({}, every topic, 1 s each): {} faulted the loop\n",
               o.joins, o.join_as, joins_faulted);
  fmt::print(
      "security: timer floor late {:.5f} -> {:.5f}, wake p99 {:.0f} -> {:.0f} us (plain -> "
      "secure window)\n",
      plain.floor.late_fraction, secure.floor.late_fraction, plain.floor.wake.p99_us,
      secure.floor.wake.p99_us);
  fmt::print(
      "security: loop p50 {:.0f} -> {:.0f} us ({:.2f}x), p99 {:.0f} -> {:.0f} us, in time "
      "{:.4f} -> {:.4f} ({} / {} cycles), enabled {} / {}\n",
      plain.stats.latency.p50_us, secure.stats.latency.p50_us, p50_ratio,
      plain.stats.latency.p99_us, secure.stats.latency.p99_us, plain.in_time(), secure.in_time(),
      static_cast<unsigned long long>(plain.stats.cycles),
      static_cast<unsigned long long>(secure.stats.cycles), plain.enabled, secure.enabled);
  printResult({{"stranger_samples_read", stranger_read},
               {"stranger_commands_accepted", stranger_accepted},
               {"stranger_setpoints_applied", setpoints_applied},
               {"stranger_actuator_commands_applied", commands_applied},
               {"spoofed_health_accepted", health_accepted},
               {"engineering_samples_read", engineering_read},
               {"engineering_commands_accepted", engineering_accepted},
               {"tcs_commands_accepted", tcs_accepted},
               {"tampered_permissions_refused", tampered_refused},
               {"expired_certificate_refused", expired_refused},
               {"loop_latency_us_p50_plain", plain.stats.latency.p50_us},
               {"loop_latency_us_p50_secure", secure.stats.latency.p50_us},
               {"loop_latency_us_p99_plain", plain.stats.latency.p99_us},
               {"loop_latency_us_p99_secure", secure.stats.latency.p99_us},
               {"secure_in_time_fraction", secure.in_time()}});
  return (plain.enabled && secure.enabled) ? 0 : 1;
}

}  // namespace

Run addSecurity(CLI::App& bench) {
  namespace cli = hexapod::cli;
  auto o = std::make_shared<SecurityOptions>();
  CLI::App* sub = bench.add_subcommand(
      "security",
      "The whole system in real time on plain DDS and with DDS-Security (throw-away identities): "
      "the loop's latency in both, then a stranger, an insider, engineering and tcs on the "
      "secure system, and the start-ups that must be refused (issue 15)");
  cli::addQuantity(*sub, "--seconds", o->seconds, cli::Dimension::Time,
                   "Loop measuring window of each system, plain and secure (after --warmup)",
                   {0, 1.0, 3600.0, "s"});
  cli::addQuantity(*sub, "--warmup", o->warmup, cli::Dimension::Time,
                   "Enabled and running before each window starts", {0, 0.0, 600.0, "s"});
  cli::addQuantity(*sub, "--probe", o->probe, cli::Dimension::Time,
                   "How long the stranger and engineering write and read", {0, 0.5, 600.0, "s"});
  cli::addDomain(*sub, o->domain, "DDS domain id (0-232) of both systems; default: 150 + pid % 50");
  sub->add_option("--log-dir", o->log_dir,
                  "Identities and the logs of every service; default: "
                  "/tmp/hexapod-bench-security-<pid>")
      ->type_name("DIR");
  sub->add_flag("--no-cpu-plan", o->no_cpu_plan, "Every service on any CPU, no idle poll");
  sub->add_option("--joins", o->joins,
                  "After the probes, this many more joins of an engineering participant reading "
                  "every topic (1 s each), each checked for a loop fault")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  sub->add_option("--join-as", o->join_as,
                  "The identity of those joins: engineering, tcs, operator, recorder, or "
                  "stranger (no certificate)")
      ->check(CLI::IsMember({"engineering", "tcs", "operator", "recorder", "stranger"}))
      ->capture_default_str();
  return [o] { return runSecurity(*o); };
}

}  // namespace hexapod::bench
