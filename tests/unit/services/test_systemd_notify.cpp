// The sd_notify messages the services send under systemd, with a datagram socket standing in
// for NOTIFY_SOCKET, and the watchdog gate that stops the pings when the loop stops.
#include "hexapod/dds/service.hpp"
#include "hexapod/dds/systemd.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>

namespace sd = hexapod::dds::systemd;

namespace {

// A bound AF_UNIX datagram socket in a fresh directory, exported as NOTIFY_SOCKET.
struct FakeSystemd {
  std::filesystem::path dir;
  int fd = -1;

  FakeSystemd() {
    char tmpl[] = "/tmp/hexapod-notify-XXXXXX";
    dir = mkdtemp(tmpl);
    const std::string path = (dir / "notify").string();
    fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    path.copy(addr.sun_path, sizeof addr.sun_path - 1);
    REQUIRE(bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0);
    setenv("NOTIFY_SOCKET", path.c_str(), 1);
  }
  ~FakeSystemd() {
    unsetenv("NOTIFY_SOCKET");
    close(fd);
    std::filesystem::remove_all(dir);
  }
  // The next message, or "" when none is queued (never waits: every send is done by then).
  std::string next() {
    char buf[4096];
    const ssize_t n = recv(fd, buf, sizeof buf, MSG_DONTWAIT);
    return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  }
};

}  // namespace

TEST_CASE("the lifecycle messages reach NOTIFY_SOCKET", "[dds][systemd]") {
  FakeSystemd systemd;
  REQUIRE(sd::enabled());
  CHECK(sd::ready());
  CHECK(systemd.next() == "READY=1");
  CHECK(sd::watchdog());
  CHECK(systemd.next() == "WATCHDOG=1");
  CHECK(sd::status(sd::statusText("FAULT", "actuator fault\nleg 3")));
  CHECK(systemd.next() == "STATUS=FAULT: actuator fault leg 3");
  CHECK(sd::stopping());
  CHECK(systemd.next() == "STOPPING=1");
  CHECK(systemd.next().empty());
}

TEST_CASE("without NOTIFY_SOCKET every call is a no-op", "[dds][systemd]") {
  unsetenv("NOTIFY_SOCKET");
  CHECK_FALSE(sd::enabled());
  CHECK_FALSE(sd::ready());
  CHECK_FALSE(sd::watchdog());
  CHECK_FALSE(sd::status("ENABLED"));
  CHECK_FALSE(sd::stopping());
  CHECK(sd::watchdogInterval().count() == 0);
}

TEST_CASE("the watchdog interval is systemd's for this process only", "[dds][systemd]") {
  setenv("WATCHDOG_USEC", "3000000", 1);
  setenv("WATCHDOG_PID", std::to_string(getpid()).c_str(), 1);
  CHECK(sd::watchdogInterval().count() == 3000000);
  setenv("WATCHDOG_PID", std::to_string(getpid() + 1).c_str(), 1);  // meant for another process
  CHECK(sd::watchdogInterval().count() == 0);
  unsetenv("WATCHDOG_USEC");
  unsetenv("WATCHDOG_PID");
}

TEST_CASE("STATUS text: state, then the Health text on one line", "[dds][systemd]") {
  CHECK(sd::statusText("ENABLED", "") == "ENABLED");
  CHECK(sd::statusText("STANDBY", "no sensor lengths") == "STANDBY: no sensor lengths");
  CHECK(sd::statusText("FAULT", std::string(300, 'x')).size() == 7 + 160);
}

TEST_CASE("the watchdog is fed only while the loop makes progress", "[dds][systemd]") {
  sd::WatchdogGate gate;
  // Before the loop reports anything (start-up), the health thread alone feeds it.
  CHECK(gate.due(0));
  CHECK(gate.due(0));
  CHECK(gate.due(1));
  CHECK_FALSE(gate.due(1));  // a stuck cycle: no progress since the last ping
  CHECK_FALSE(gate.due(1));
  CHECK(gate.due(5));  // moving again
  CHECK_FALSE(gate.due(5));
}

TEST_CASE("every service takes the shared option --check-config", "[dds][systemd]") {
  hexapod::dds::ServiceArgs a;
  std::ostringstream out, err;
  const auto rc = hexapod::dds::parseServiceArgs(
      "controller", {"--config", "x.pbtxt", "--check-config"}, {}, "", a, out, err);
  CHECK_FALSE(rc.has_value());
  CHECK(a.check_config);
  hexapod::dds::ServiceArgs b;
  CHECK_FALSE(
      hexapod::dds::parseServiceArgs("controller", {"--config", "x.pbtxt"}, {}, "", b, out, err)
          .has_value());
  CHECK_FALSE(b.check_config);
}
