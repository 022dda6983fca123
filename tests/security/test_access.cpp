// DDS-Security on real participants (dds::Node, domains 90-94 and 97): the deployed governance and
// permissions (deploy/security/) with identities made by tools/hexapod-pki, the participant
// profiles built from deploy/qos/single_host.xml by hexapod::security::withSecurity.
// Waits are bounded by sample counts (a 10 s cap only turns a hang into a failure).
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "hexapod/dds/launcher.hpp"
#include "hexapod/dds/node.hpp"
#include "hexapod/dds/peer_identity.hpp"
#include "hexapod/security/security.hpp"
#include "pki_fixture.hpp"

namespace fs = std::filesystem;
namespace hd = hexapod::dds;
namespace msg = hexapod::msg;
namespace sec = hexapod::security;
using Catch::Matchers::Contains;

namespace {

std::string readText(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// One profiles file per process (Fast DDS keeps profile names global): the plain
// "hexapod.participant" of single_host.xml plus "sec.NAME" for every identity the tests use,
// and broken ones whose files are made here.
struct Profiles {
  fs::path dir;
  std::string file;
  std::map<std::string, sec::IdentityFiles> broken;

  Profiles() {
    const std::string pki = sec::test::pkiDir();
    dir = fs::temp_directory_path() / ("hexapod-sec-dds-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::string xml = readText(fs::path(HEXAPOD_SOURCE_DIR) / "deploy/qos/single_host.xml");
    const std::string open = "<participant profile_name=\"hexapod.participant\">";
    const std::size_t a = xml.find(open);
    const std::size_t b = xml.find("</participant>", a);
    REQUIRE(a != std::string::npos);
    const std::string base = xml.substr(a, b + 14 - a);
    const std::string site = pki + "/site";

    const sec::IdentityFiles ctl = sec::identityFiles(site, "controller");
    sec::IdentityFiles tampered = ctl;
    tampered.permissions = (dir / "permissions_tampered.p7s").string();
    std::string p = readText(ctl.permissions);
    const std::size_t deny = p.find("<default>DENY</default>");
    REQUIRE(deny != std::string::npos);
    p.replace(deny, 23, "<default>ALLOW</default>");
    std::ofstream(tampered.permissions) << p;
    sec::IdentityFiles foreign = sec::identityFiles(site, "tcs");
    const sec::IdentityFiles theirs = sec::identityFiles(pki + "/foreign", "tcs");
    foreign.certificate = theirs.certificate;
    foreign.private_key = theirs.private_key;
    broken = {{"tampered", tampered},
              {"foreign", foreign},
              {"expired", sec::identityFiles(site, "hexapod_sim")},
              {"revoked", sec::identityFiles(site, "actuator_io")},
              {"no_grant", sec::identityFiles(site, "state_estimator")}};

    std::string extra =
        "  <library_settings><intraprocess_delivery>OFF</intraprocess_delivery>"
        "</library_settings>\n";
    auto add = [&](const std::string& name, const sec::IdentityFiles& f) {
      std::string profile = base;
      profile.replace(0, open.size(), "<participant profile_name=\"sec." + name + "\">");
      extra += "  " + sec::withSecurity(profile, "sec." + name, f) + "\n";
    };
    for (const char* n : {"trajectory_planner", "controller", "operator", "tcs", "engineering",
                          "injector", "recorder", "encoder_io"})
      add(n, sec::identityFiles(site, n));
    for (const auto& [name, f] : broken) add(name, f);
    xml.insert(xml.rfind("</profiles>"), extra);
    file = (dir / "profiles.xml").string();
    std::ofstream(file) << xml;
  }
  ~Profiles() { fs::remove_all(dir); }
};

const Profiles& profiles() {
  static Profiles p;
  return p;
}

std::unique_ptr<hd::Node> node(int domain, const std::string& profile) {
  return std::make_unique<hd::Node>(
      hd::NodeOptions(domain, profiles().file, profile, profile.substr(profile.find('.') + 1)));
}

// Repeats `step` until `done` or 10 s.
template <class Step, class Done>
void until(Step step, Done done) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!done() && std::chrono::steady_clock::now() < end) {
    step();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

}  // namespace

// The stranger runs in a child process (forked before any participant exists): a participant in
// the same process could be served by Fast DDS's intraprocess path, which is not the network the
// threat comes from.
TEST_CASE("a participant without a certificate reads and writes nothing", "[security]") {
  profiles();
  int to_child[2], from_child[2];
  REQUIRE(::pipe(to_child) == 0);
  REQUIRE(::pipe(from_child) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::close(to_child[1]);
    ::close(from_child[0]);
    int report[3] = {0, 0, 0};
    {
      auto stranger = node(90, "hexapod.participant");
      std::atomic<int> stolen{0};
      auto spy = stranger->reader<msg::Setpoint>(
          hd::topic::kSetpoint, hd::qos::kMonitor,
          [&](const msg::Setpoint& s, const auto&) { stolen += s.move_id() != 666; });
      auto forger = stranger->writer<msg::Setpoint>(hd::topic::kSetpoint, hd::qos::kLoop);
      msg::Setpoint evil;
      evil.move_id(666);
      evil.enable(true);
      ::fcntl(to_child[0], F_SETFL, O_NONBLOCK);
      char c;
      // Forges until the parent closes its end (or 15 s), then reports.
      for (int i = 0; i < 7500 && ::read(to_child[0], &c, 1) != 0; ++i) {
        forger->write(evil);
        report[1] = std::max(report[1], spy->matched());
        report[2] = std::max(report[2], forger->matched());
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
      report[0] = stolen;
    }
    [[maybe_unused]] auto n = ::write(from_child[1], report, sizeof report);
    ::_exit(0);
  }
  ::close(to_child[0]);
  ::close(from_child[1]);
  auto planner = node(90, "sec.trajectory_planner");
  auto controller = node(90, "sec.controller");
  std::atomic<int> good{0}, forged{0};
  auto ctl_reader = controller->reader<msg::Setpoint>(
      hd::topic::kSetpoint, hd::qos::kLoop,
      [&](const msg::Setpoint& s, const auto&) { ++(s.move_id() == 666 ? forged : good); });
  auto writer = planner->writer<msg::Setpoint>(hd::topic::kSetpoint, hd::qos::kLoop);
  msg::Setpoint s;
  // Past discovery (the stranger announces itself within 0.5 s), then 500 samples.
  until([&] { writer->write(s); }, [&] { return good >= 500; });
  ::close(to_child[1]);
  int report[3] = {-1, -1, -1};
  const auto got = ::read(from_child[0], report, sizeof report);
  int status = 0;
  ::waitpid(pid, &status, 0);
  REQUIRE(got == static_cast<long>(sizeof report));
  CHECK(good >= 500);
  CHECK(forged == 0);
  CHECK(report[0] == 0);  // samples the stranger read, not counting its own
  CHECK(report[1] == 1);  // writers its reader matched: its own only
  CHECK(report[2] == 1);  // readers its writer matched: its own only
}

TEST_CASE("only the granted identity may create a writer", "[security]") {
  auto op = node(91, "sec.operator");
  CHECK_THROWS_AS(op->writer<msg::Setpoint>(hd::topic::kSetpoint, hd::qos::kLoop), hd::DdsError);
  CHECK_THROWS_AS(op->writer<msg::ActuatorCommand>(hd::topic::kActuatorCommand, hd::qos::kLoop),
                  hd::DdsError);
  CHECK_NOTHROW(op->writer<msg::HexapodCommand>(hd::topic::kHexapodCommand, hd::qos::kCommand));
  auto planner = node(91, "sec.trajectory_planner");
  CHECK_THROWS_AS(
      planner->writer<msg::ActuatorCommand>(hd::topic::kActuatorCommand, hd::qos::kLoop),
      hd::DdsError);
  CHECK_NOTHROW(planner->writer<msg::Setpoint>(hd::topic::kSetpoint, hd::qos::kLoop));
  auto controller = node(91, "sec.controller");
  CHECK_NOTHROW(
      controller->writer<msg::ActuatorCommand>(hd::topic::kActuatorCommand, hd::qos::kLoop));
  CHECK_THROWS_AS(
      controller->writer<msg::HexapodCommand>(hd::topic::kHexapodCommand, hd::qos::kCommand),
      hd::DdsError);
}

TEST_CASE("engineering and the recorder read everything, engineering writes nothing",
          "[security]") {
  auto tcs = node(92, "sec.tcs");
  auto eng = node(92, "sec.engineering");
  auto rec = node(92, "sec.recorder");
  std::atomic<int> eng_read{0}, rec_read{0};
  auto eng_reader = eng->reader<msg::HexapodCommand>(hd::topic::kHexapodCommand, hd::qos::kCommand,
                                                     [&](const auto&, const auto&) { ++eng_read; });
  auto rec_reader = rec->reader<msg::HexapodCommand>(hd::topic::kHexapodCommand, hd::qos::kCommand,
                                                     [&](const auto&, const auto&) { ++rec_read; });
  CHECK_NOTHROW(eng->reader<msg::ActuatorCommand>(hd::topic::kActuatorCommand, hd::qos::kMonitor,
                                                  [](const auto&, const auto&) {}));
  CHECK_THROWS_AS(eng->writer<msg::HexapodCommand>(hd::topic::kHexapodCommand, hd::qos::kCommand),
                  hd::DdsError);
  CHECK_THROWS_AS(eng->writer<msg::Setpoint>(hd::topic::kSetpoint, hd::qos::kLoop), hd::DdsError);
  CHECK_THROWS_AS(eng->writer<msg::Health>(hd::topic::healthTopic("controller"), hd::qos::kHealth),
                  hd::DdsError);
  auto writer = tcs->writer<msg::HexapodCommand>(hd::topic::kHexapodCommand, hd::qos::kCommand);
  msg::HexapodCommand c;
  c.sender("tcs");
  until(
      [&] {
        c.command_id(c.command_id() + 1);
        writer->write(c);
      },
      [&] { return eng_read >= 5 && rec_read >= 5; });
  CHECK(eng_read >= 5);
  CHECK(rec_read >= 5);
}

TEST_CASE("the fault injectors' identity writes simulated faults and nothing that commands",
          "[security]") {
  auto inj = node(93, "sec.injector");
  auto op = node(93, "sec.operator");
  CHECK_NOTHROW(inj->writer<msg::SimFault>(hd::topic::kSimFault, hd::qos::kCommand));
  CHECK_NOTHROW(inj->reader<msg::ActuatorCommand>(hd::topic::kActuatorCommand, hd::qos::kMonitor,
                                                  [](const auto&, const auto&) {}));
  CHECK_THROWS_AS(inj->writer<msg::HexapodCommand>(hd::topic::kHexapodCommand, hd::qos::kCommand),
                  hd::DdsError);
  CHECK_THROWS_AS(inj->writer<msg::Setpoint>(hd::topic::kSetpoint, hd::qos::kLoop), hd::DdsError);
  CHECK_THROWS_AS(inj->writer<msg::Health>(hd::topic::healthTopic("hexapod_sim"), hd::qos::kHealth),
                  hd::DdsError);
  // Nobody else may: the operator (who may command) cannot inject a fault.
  CHECK_THROWS_AS(op->writer<msg::SimFault>(hd::topic::kSimFault, hd::qos::kCommand), hd::DdsError);
}

TEST_CASE("Health: a service may write its own Health topic only", "[security]") {
  auto enc = node(93, "sec.encoder_io");
  // One topic per service (docs/security.md, "Health"): encoder_io cannot publish the
  // controller's, nor a shared one.
  CHECK_NOTHROW(enc->writer<msg::Health>(hd::topic::healthTopic("encoder_io"), hd::qos::kHealth));
  CHECK_THROWS_AS(enc->writer<msg::Health>(hd::topic::healthTopic("controller"), hd::qos::kHealth),
                  hd::DdsError);
  CHECK_THROWS_AS(enc->writer<msg::Health>("hexapod/Health", hd::qos::kHealth), hd::DdsError);
}

TEST_CASE("broken identities are refused at participant creation, named by our check",
          "[security]") {
  const auto& p = profiles();
  const std::map<std::string, std::string> why = {
      {"tampered", "permissions: signature does not verify"},
      {"foreign", "certificate not signed by the identity CA"},
      {"expired", "certificate expired"},
      {"revoked", "certificate revoked"},
      {"no_grant", "no grant for CN=state_estimator,O=hexapod"}};
  for (const auto& [name, reason] : why) {
    INFO(name);
    const sec::IdentityFiles& f = p.broken.at(name);
    std::string message;
    try {
      sec::checkIdentity(f);
    } catch (const sec::SecurityError& e) {
      message = e.what();
    }
    CHECK_THAT(message, Contains(reason));
    const std::string& named =
        name == "tampered" || name == "no_grant" ? f.permissions : f.certificate;
    CHECK_THAT(message, Contains(named + ": "));
    CHECK_THROWS_AS(node(94, "sec." + name), hd::DdsError);
  }
}

TEST_CASE("a reader learns the certificate subject of a sample's writer", "[security]") {
  auto planner = node(97, "sec.trajectory_planner");
  hd::PeerIdentities peers(planner->participant());
  auto tcs = node(97, "sec.tcs");
  std::mutex m;
  std::string subject, sender;
  auto reader = planner->reader<msg::HexapodCommand>(
      hd::topic::kHexapodCommand, hd::qos::kCommand,
      [&](const msg::HexapodCommand& c, const eprosima::fastdds::dds::SampleInfo& info) {
        std::lock_guard<std::mutex> lock(m);
        subject = peers.subjectOf(info.sample_identity.writer_guid());
        sender = c.sender();
      });
  auto writer = tcs->writer<msg::HexapodCommand>(hd::topic::kHexapodCommand, hd::qos::kCommand);
  msg::HexapodCommand c;
  c.sender("operator");  // self-declared: a lie the subject exposes
  until(
      [&] {
        c.command_id(c.command_id() + 1);
        writer->write(c);
      },
      [&] {
        std::lock_guard<std::mutex> lock(m);
        return !sender.empty();
      });
  std::lock_guard<std::mutex> lock(m);
  CHECK(sender == "operator");
  CHECK(subject == "CN=tcs,O=hexapod");
}

// The planner itself (a process, DDS-Security through NodeOptions::security and --security):
// its ack names the writer's certificate subject, and an identity whose CN is not among its
// `commanders` (here tcs only) is refused UNAUTHORIZED. Domain 96. No controller runs: the
// planner's answers to tcs are whatever its state allows, never UNAUTHORIZED.
TEST_CASE("the planner acks with the authenticated identity and refuses a non-commander",
          "[security]") {
  const auto& p = profiles();
  const std::string site = sec::test::pkiDir() + "/site";
  const fs::path src = HEXAPOD_SOURCE_DIR;
  std::string config = readText(src / "deploy/services/trajectory_planner.pbtxt");
  for (const std::string rel : {"../qos/", "../geometry/"}) {
    const std::string abs = (src / "deploy" / rel.substr(3)).string() + "/";
    for (std::size_t at = config.find(rel); at != std::string::npos; at = config.find(rel, at))
      config.replace(at, rel.size(), abs);
  }
  config += "\ncommanders: \"tcs\"\n";
  const std::string config_file = (p.dir / "planner_tcs_only.pbtxt").string();
  std::ofstream(config_file) << config;

  hd::ProcessGroup group;
  group.spawn("trajectory_planner",
              {HEXAPOD_PLANNER_BIN, "--config", config_file, "--domain", "96", "--security", site,
               "--cpus", "any", "--log-dir", p.dir.string()},
              (p.dir / "planner.out").string());
  auto secureNode = [&](const std::string& name) {
    hd::NodeOptions o(96, p.file, "hexapod.participant", name);
    o.security = sec::identityFiles(site, name);
    return std::make_unique<hd::Node>(o);
  };
  auto tcs = secureNode("tcs");
  auto op = secureNode("operator");
  std::mutex m;
  std::map<std::string, msg::CommandAck> acks;  // by sender
  auto on_ack = [&](const msg::CommandAck& a, const auto&) {
    std::lock_guard<std::mutex> l(m);
    acks[a.sender().to_string()] = a;
  };
  auto tcs_acks = tcs->reader<msg::CommandAck>(hd::topic::kCommandAck, hd::qos::kCommand, on_ack);
  auto tcs_out = tcs->writer<msg::HexapodCommand>(hd::topic::kHexapodCommand, hd::qos::kCommand);
  auto op_out = op->writer<msg::HexapodCommand>(hd::topic::kHexapodCommand, hd::qos::kCommand);
  msg::HexapodCommand c;
  c.kind(msg::CMD_HOME);
  std::uint64_t id = 0;
  until(
      [&] {
        c.command_id(++id);
        c.sender("claims-tcs");  // what the command says about itself counts for nothing
        op_out->write(c);
        c.sender("tcs-client");
        tcs_out->write(c);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      },
      [&] {
        std::lock_guard<std::mutex> l(m);
        return acks.count("claims-tcs") && acks.count("tcs-client");
      });
  group.stopAll();
  std::lock_guard<std::mutex> l(m);
  INFO(readText(p.dir / "planner.out"));
  REQUIRE(acks.count("claims-tcs"));
  REQUIRE(acks.count("tcs-client"));
  CHECK(acks["claims-tcs"].result() == msg::ACK_UNAUTHORIZED);
  CHECK(acks["claims-tcs"].identity().to_string() == "CN=operator,O=hexapod");
  CHECK_THAT(acks["claims-tcs"].reason().to_string(), Contains("may not command"));
  CHECK(acks["tcs-client"].result() != msg::ACK_UNAUTHORIZED);
  CHECK(acks["tcs-client"].identity().to_string() == "CN=tcs,O=hexapod");
  CHECK_THAT(readText(p.dir / "trajectory_planner.log"),
             Contains("from CN=tcs,O=hexapod (sender 'tcs-client')"));
}
