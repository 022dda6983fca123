#pragma once
// Starts the whole system for one test on a private domain, with its logs under the build
// tree; stops only what it started when the test ends.
#include "hexapod/dds/launcher.hpp"
#include "hexapod/dds/monitor.hpp"
#include "hexapod/dds/pose_msg.hpp"
#include "hexapod/kinematics/pose.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>

namespace hexapod::test {

inline std::string logDir(const std::string& test) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("hexapod-it-" + test + "-" + std::to_string(getpid()));
  std::filesystem::create_directories(d);
  return d.string();
}

struct System {
  dds::SystemOptions options;
  dds::ProcessGroup group;
  std::unique_ptr<dds::Node> node;
  std::unique_ptr<dds::Monitor> monitor;

  System(int domain, dds::ClockMode clock, const std::string& name) {
    options.domain_id = domain;
    options.clock = clock;
    options.bin_dir = HEXAPOD_BIN_DIR;
    options.deploy_dir = HEXAPOD_DEPLOY_DIR_FOR_TESTS;
    // A copy of deploy/ with one file changed (e.g. the plain law in controller.pbtxt) to
    // compare against; the default is the source tree's.
    if (const char* d = std::getenv("HEXAPOD_TEST_DEPLOY_DIR"); d && *d) options.deploy_dir = d;
    options.log_dir = logDir(name);
    // ctest runs two systems at once on this 2-CPU machine: a CPU plan in the configs (the loop
    // on one CPU, kept from halting; none deployed) is for one system per machine.
    options.cpu_plan = false;
  }
  /// A copy of `service`'s config (in the log dir, its "../" paths made absolute) with the
  /// top-level field `key` set to `value` (replaced where the file has it, else appended); the
  /// system starts the service with it. Call before start(); returns the copy's path.
  std::string overrideConfig(const std::string& service, const std::string& key,
                             const std::string& value) {
    std::ifstream in(options.deploy_dir + "/services/" + service + ".pbtxt");
    if (!in) throw std::runtime_error("no config for " + service + " in " + options.deploy_dir);
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    for (std::size_t p; (p = s.find("\"../")) != std::string::npos;)
      s.replace(p, 4, "\"" + options.deploy_dir + "/");
    const std::string line = key + ": " + value;
    const auto at = s.find("\n" + key + ":");
    if (at == std::string::npos)
      s += "\n" + line + "\n";
    else
      s.replace(at + 1, s.find('\n', at + 1) - (at + 1), line);
    const std::string path = options.log_dir + "/" + service + ".pbtxt";
    std::ofstream(path) << s;
    for (auto& c : options.configs)
      if (c.first == service) c.second = path;
    if (std::none_of(options.configs.begin(), options.configs.end(),
                     [&](const auto& c) { return c.first == service; }))
      options.configs.emplace_back(service, path);
    return path;
  }
  void start() {
    dds::startSystem(group, options);
    node = std::make_unique<dds::Node>(
        dds::NodeOptions{options.domain_id, options.deploy_dir + "/qos/single_host.xml",
                         "hexapod.participant", "integration-test", 0});
    monitor = std::make_unique<dds::Monitor>(*node);
  }
  bool ready() const {
    return monitor->waitReady({"hexapod_sim", "encoder_io", "state_estimator", "controller",
                               "actuator_io", "trajectory_planner"},
                              std::chrono::seconds(30)) &&
           dds::Monitor::waitUntil(
               [&] {
                 auto s = monitor->state();
                 return s && s->valid();
               },
               std::chrono::seconds(10)) &&
           settle();
  }
  /// Discovery (this participant joining matches every endpoint again) briefly stalls the
  /// loop on this 2-core VM: let it finish before closing the loop.
  static bool settle() {
    std::this_thread::sleep_for(std::chrono::milliseconds(2000));
    return true;
  }
  /// ENABLE through the TCS, then waits until the controller commands FORCE (the loop closed).
  bool enableAndWaitForForce() const {
    return command(msg::CMD_ENABLE, {0, 0, 0}, {0, 0, 0}, std::chrono::seconds(10)) ==
               msg::ACK_COMPLETED &&
           dds::Monitor::waitUntil(
               [&] {
                 auto c = monitor->command();
                 return c && c->mode() == msg::ACTUATOR_FORCE;
               },
               std::chrono::seconds(10));
  }
  /// Sends a command, waits for its final ack; returns the ack result.
  msg::AckResult command(msg::CommandKind kind, std::array<double, 3> t = {0, 0, 0},
                         std::array<double, 3> r = {0, 0, 0},
                         std::chrono::milliseconds timeout = std::chrono::seconds(60)) const {
    msg::HexapodCommand c;
    c.kind(kind);
    c.target().translation_m(t);
    c.target().rotation_rad(r);
    const auto id = monitor->send(c);
    msg::CommandAck ack;
    if (!monitor->waitAck(id, {msg::ACK_COMPLETED}, timeout, &ack))
      return msg::ACK_IN_PROGRESS;  // timed out
    return ack.result();
  }
  ~System() {
    monitor.reset();
    node.reset();
    group.stopAll();
  }
};

using dds::toPose;

}  // namespace hexapod::test
