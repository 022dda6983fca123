#include "system.hpp"

#include "../process.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <signal.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <regex>
#include <stdexcept>
#include <thread>

namespace hexapod::bench::faults {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {
// A recorded sample's time is its writer's (source_ns: the same host's wall clock), not the
// recorder's reception: a recorder that lags under load receives it later.
bool inRecordedWindow(const nlohmann::json& j, std::uint64_t after_ns, std::uint64_t before_ns) {
  const auto t = j.value("source_ns", j.value("reception_ns", std::uint64_t{0}));
  return t >= after_ns && t < before_ns;
}

const std::vector<std::string> kLoop = {"hexapod_sim",     "actuator_io", "controller",
                                        "state_estimator", "encoder_io",  "trajectory_planner"};
}  // namespace

FaultSystem::FaultSystem(SystemSetup setup) : setup_(std::move(setup)) {
  options_.domain_id = setup_.domain;
  options_.clock = setup_.clock;
  options_.log_dir = setup_.dir + "/logs";
  options_.log_level = setup_.log_level;
  // Several systems may share this machine (ctest -j2): no CPU plan, as the integration tests.
  options_.cpu_plan = false;
  options_.services = kLoop;
}

FaultSystem::~FaultSystem() {
  observer_.reset();
  inject_node_.reset();
  monitor_.reset();
  node_.reset();
  for (const auto& c : group_.children())
    if (c.running) ::kill(c.pid, SIGCONT);  // a stopped child cannot act on SIGTERM
  group_.stopAll();
}

void FaultSystem::start() {
  fs::create_directories(options_.log_dir);
  const std::string bin = dds::executableDir(), deploy = dds::defaultDeployDir();
  std::vector<std::string> recorder = {bin + "/recorder",
                                       "--config",
                                       deploy + "/services/recorder.pbtxt",
                                       "--domain",
                                       std::to_string(options_.domain_id),
                                       "--output",
                                       setup_.dir + "/rec",
                                       "--log-dir",
                                       options_.log_dir,
                                       "--cpus",
                                       "any"};
  if (setup_.secure) {
    options_.security_dir = setup_.dir + "/pki";
    dds::makeThrowawayPki(options_.security_dir, dds::pkiIdentities());
    recorder.insert(recorder.end(), {"--security", options_.security_dir});
  }
  group_.spawn("recorder", recorder, options_.log_dir + "/recorder.out");
  std::this_thread::sleep_for(1000ms);
  dds::startSystem(group_, options_);
  auto nodeAs = [&](const std::string& name, const std::string& identity) {
    dds::NodeOptions n{options_.domain_id, deploy + "/qos/single_host.xml", "hexapod.participant",
                       name, 20};
    if (setup_.secure) n.security = security::identityFiles(options_.security_dir, identity);
    return n;
  };
  node_ = std::make_unique<dds::Node>(nodeAs("hexapod-bench", "operator"));
  monitor_ = std::make_unique<dds::Monitor>(*node_);
  if (setup_.secure)
    inject_node_ = std::make_unique<dds::Node>(nodeAs("hexapod-bench-injector", "injector"));
  observer_ = std::make_unique<Observer>(inject_node_ ? *inject_node_ : *node_);
  if (!monitor_->waitReady(kLoop, 30s))
    throw std::runtime_error("the system did not come up within 30 s (logs in " + options_.log_dir +
                             ")");
  if (!dds::Monitor::waitUntil(
          [&] {
            const auto s = monitor_->state();
            return s && s->valid();
          },
          10s))
    throw std::runtime_error("no valid estimate within 10 s (logs in " + options_.log_dir + ")");
  std::this_thread::sleep_for(2000ms);  // discovery settles (system_fixture.hpp says why)
  // The recorder records the loop (its Health.cycles counts the samples it took): on a loaded
  // machine its discovery of the loop's writers can lag the loop's by seconds, and a fault
  // injected before would not be in the recording.
  auto recorded_samples = [&]() -> std::uint64_t {
    const auto h = monitor_->health();
    const auto it = h.find("recorder");
    return it == h.end() ? 0 : it->second.cycles();
  };
  const std::uint64_t c0 = recorded_samples();
  if (!dds::Monitor::waitUntil([&] { return recorded_samples() > c0 + 3000; }, 20s))
    throw std::runtime_error("the recorder took no loop samples within 20 s (logs in " +
                             options_.log_dir + ")");
}

bool FaultSystem::command(msg::CommandKind kind, std::initializer_list<msg::AckResult> results,
                          double timeout_s, msg::CommandAck* ack,
                          const std::array<double, 3>& by_m) {
  msg::HexapodCommand c;
  c.kind(kind);
  c.target().translation_m(by_m);
  c.target().rotation_rad({0, 0, 0});
  const auto id = monitor_->send(c);
  msg::CommandAck a;
  const bool got = monitor_->waitAck(
      id, results, std::chrono::milliseconds(static_cast<long long>(timeout_s * 1e3)), &a);
  if (ack) *ack = a;
  return got;
}

bool FaultSystem::enable(std::string& why) {
  msg::CommandAck a;
  if (!command(msg::CMD_ENABLE, {msg::ACK_COMPLETED, msg::ACK_REJECTED, msg::ACK_FAILED}, 10, &a)) {
    why = "enable: no final ack within 10 s";
    return false;
  }
  if (a.result() != msg::ACK_COMPLETED) {
    why = "enable refused: " + a.reason().to_string();
    return false;
  }
  // The controller commands force once the setpoint's enable edge reached it.
  if (!dds::Monitor::waitUntil(
          [&] {
            const auto c = monitor_->command();
            return c && c->mode() == msg::ACTUATOR_FORCE;
          },
          5s)) {
    why = "enabled, but no force command within 5 s";
    return false;
  }
  return true;
}

bool FaultSystem::clearAndEnable(std::string& why) {
  msg::CommandAck a;
  // CLEAR_FAULT (FAULT -> DISABLED; rejected when not in FAULT), then DISABLE so the ENABLE
  // below is an edge the controller sees (its latched fault clears on it).
  command(msg::CMD_CLEAR_FAULT, {msg::ACK_COMPLETED, msg::ACK_REJECTED}, 5, &a);
  command(msg::CMD_DISABLE, {msg::ACK_COMPLETED, msg::ACK_REJECTED, msg::ACK_FAILED}, 30, &a);
  std::this_thread::sleep_for(200ms);
  return enable(why);
}

bool FaultSystem::setSpeed(double mps) {
  msg::HexapodCommand c;
  c.kind(msg::CMD_SET_LIMITS);
  c.limits().translation_velocity_mps(mps);
  const auto id = monitor_->send(c);
  msg::CommandAck a;
  return monitor_->waitAck(id, {msg::ACK_COMPLETED, msg::ACK_REJECTED}, 10s, &a) &&
         a.result() == msg::ACK_COMPLETED;
}

double FaultSystem::startMove(const std::array<double, 3>& by_m, std::uint64_t* id_out) {
  msg::HexapodCommand c;
  c.kind(msg::CMD_MOVE_RELATIVE);
  c.target().translation_m(by_m);
  c.target().rotation_rad({0, 0, 0});
  const auto id = monitor_->send(c);
  if (id_out) *id_out = id;
  msg::CommandAck a;
  if (!monitor_->waitAck(id, {msg::ACK_ACCEPTED, msg::ACK_REJECTED, msg::ACK_FAILED}, 10s, &a) ||
      a.result() != msg::ACK_ACCEPTED)
    return -1;
  return a.planned_duration_s();
}

bool FaultSystem::waitSteps(std::uint64_t from_seq, std::uint64_t steps, double timeout_s) const {
  return dds::Monitor::waitUntil(
      [&] { return observer_->lastTruthSeq() >= from_seq + steps; },
      std::chrono::milliseconds(static_cast<long long>(timeout_s * 1e3)));
}

void FaultSystem::restart(const std::string& service) {
  // A new child under its own name: ProcessGroup finds children by name, the first one first.
  ++restarts_;
  group_.spawn(service + "#" + std::to_string(restarts_), dds::serviceCommand(options_, service),
               options_.log_dir + "/" + service + "-" + std::to_string(restarts_) + ".out");
}

bool FaultSystem::recover(std::string& why) {
  // The cause must be gone first: a valid, fresh estimate.
  if (!dds::Monitor::waitUntil(
          [&] {
            const auto s = monitor_->state();
            return s && s->valid() && dds::wallNs() - monitor_->lastStateRecvNs() < 100'000'000;
          },
          15s)) {
    why = "recover: no valid estimate within 15 s";
    return false;
  }
  std::this_thread::sleep_for(500ms);
  if (!clearAndEnable(why)) {
    why = "recover: " + why;
    return false;
  }
  msg::CommandAck a;
  std::uint64_t id = 0;
  move_sign_ = -move_sign_;
  if (startMove({0.5e-3 * move_sign_, 0, 0}, &id) < 0) {
    why = "recover: the move was not accepted";
    return false;
  }
  if (!monitor_->waitAck(id, {msg::ACK_COMPLETED, msg::ACK_FAILED}, 60s, &a) ||
      a.result() != msg::ACK_COMPLETED) {
    why = "recover: the move did not complete: " + a.reason().to_string();
    return false;
  }
  return true;
}

void FaultSystem::stopRecorder() {
  if (recorder_stopped_) return;
  recorder_stopped_ = true;
  group_.signal("recorder", SIGTERM);
  if (group_.wait("recorder", 20s) < 0) group_.signal("recorder", SIGKILL);
}

bool FaultSystem::exportTopic(const std::string& topic, const std::string& out) {
  stopRecorder();  // its segments closed
  const pid_t pid =
      proc::spawn({dds::executableDir() + "/hexapod-log", "export", setup_.dir + "/rec", "--topic",
                   topic, "--format", "jsonl", "--no-progress", "-o", out},
                  out + ".log");
  return proc::waitFor(pid, nullptr, 120) == 0;
}

RecordedRefusals FaultSystem::recordedRefusals(std::uint64_t after_wall_ns,
                                               std::uint64_t before_wall_ns) {
  RecordedRefusals r;
  auto inWindow = [&](const nlohmann::json& j) {
    return inRecordedWindow(j, after_wall_ns, before_wall_ns);
  };
  auto lines = [&](const std::string& topic, const std::string& file, auto&& each) {
    if (!exportTopic(topic, file)) return false;
    std::ifstream in(file);
    std::string line;
    while (std::getline(in, line)) {
      const auto j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_object() && inWindow(j)) each(j);
    }
    return true;
  };
  // The counts are totals since the service started: the largest one recorded in the window.
  const std::regex controller(R"(refused (\d+) setpoints, (\d+) states)");
  const std::regex estimator(R"(refused (\d+) sensor samples)");
  r.read = lines("hexapod/Health/*", setup_.dir + "/health.jsonl", [&](const nlohmann::json& j) {
    const std::string text = j.value("text", std::string{});
    std::smatch m;
    if (std::regex_search(text, m, controller)) {
      r.setpoints = std::max(r.setpoints, static_cast<std::uint64_t>(std::stoull(m[1].str())));
      r.states = std::max(r.states, static_cast<std::uint64_t>(std::stoull(m[2].str())));
    } else if (std::regex_search(text, m, estimator)) {
      r.sensor_samples =
          std::max(r.sensor_samples, static_cast<std::uint64_t>(std::stoull(m[1].str())));
    }
  });
  r.read = lines("hexapod/ActuatorFeedback", setup_.dir + "/feedback.jsonl",
                 [&](const nlohmann::json& j) {
                   r.commands = std::max(r.commands, j.value("refused", std::uint64_t{0}));
                 }) &&
           r.read;
  return r;
}

bool FaultSystem::recorded(std::uint64_t after_wall_ns, std::uint64_t before_wall_ns,
                           std::string& what) {
  auto inWindow = [&](const nlohmann::json& j) {
    return inRecordedWindow(j, after_wall_ns, before_wall_ns);
  };
  const std::string health = setup_.dir + "/health.jsonl";
  if (exportTopic("hexapod/Health/*", health)) {
    std::ifstream in(health);
    std::string line;
    while (std::getline(in, line)) {
      const auto j = nlohmann::json::parse(line, nullptr, false);
      if (!j.is_object() || !j.contains("service") || !j.contains("state")) continue;
      const std::string service = j["service"].is_string() ? j["service"].get<std::string>() : "";
      // The recorder's own Health is not the loop's; the simulated hardware's counts (its
      // amplifiers' watchdog: "drive silent").
      if (service == "recorder") continue;
      if (!inWindow(j)) continue;
      const std::string state = j["state"].dump(), reason = j["reason"].dump();
      const bool fault = state.find("FAULT") != std::string::npos;
      const bool why = reason.find("NONE") == std::string::npos &&
                       reason.find("WAITING") == std::string::npos && reason != "0";
      if (fault || (why && state.find("ENABLED") == std::string::npos)) {
        what = fmt::format("Health {} {} {} \"{}\"", service, j["state"].dump(), j["reason"].dump(),
                           j.value("text", std::string{}));
        return true;
      }
    }
  }
  const std::string cmds = setup_.dir + "/commands.jsonl";
  if (exportTopic("hexapod/ActuatorCommand", cmds)) {
    std::ifstream in(cmds);
    std::string line;
    while (std::getline(in, line)) {
      const auto j = nlohmann::json::parse(line, nullptr, false);
      if (!j.is_object() || !inWindow(j)) continue;
      const auto fc = j.value("fault_code", 0u);
      if (fc != 0 || j.value("input_stale", false)) {
        what = fmt::format("ActuatorCommand fault_code {} input_stale {}", fc,
                           j.value("input_stale", false));
        return true;
      }
    }
  }
  what = "neither a fault Health nor a faulted ActuatorCommand in the recording";
  return false;
}

}  // namespace hexapod::bench::faults
