// Every service binary, hexapod-run and hexapod-bench keep the command-line convention
// (hexapod::cli): --help on stdout with exit 0 and every option described, --version, a
// misspelt option named with the closest one, a bad --domain named, all exit 2 on stderr.
// None of these starts a DDS participant: every case ends before the config is read.
#include <fmt/format.h>
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Catch::Matchers::Contains;

struct Run {
  int code = -1;
  std::string out, err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The program's stdout and stderr apart: the convention puts help on one, errors on the other.
Run run(const std::string& exe, const std::vector<std::string>& args) {
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("hexapod-cli-" + std::to_string(getpid())))
          .string();
  std::filesystem::create_directories(dir);
  std::string cmd = "'" + std::string(HEXAPOD_BIN_DIR) + "/" + exe + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  cmd += " >'" + dir + "/out' 2>'" + dir + "/err' </dev/null";
  const int st = std::system(cmd.c_str());
  Run r;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : 128;
  r.out = slurp(dir + "/out");
  r.err = slurp(dir + "/err");
  std::filesystem::remove_all(dir);
  return r;
}

const std::vector<std::string> kServices = {"hexapod_sim", "encoder_io",  "state_estimator",
                                            "controller",  "actuator_io", "trajectory_planner",
                                            "recorder"};

std::string deploy() { return HEXAPOD_DEPLOY_DIR_FOR_TESTS; }

}  // namespace

TEST_CASE("cli: every service has --help on stdout, exit 0, every option described",
          "[integration][cli]") {
  for (const auto& s : kServices) {
    INFO(s);
    const Run r = run(s, {"--help"});
    CHECK(r.code == 0);
    CHECK(r.err.empty());
    for (const char* opt : {"--config", "--domain", "--profile", "--clock", "--log-dir",
                            "--log-level", "--rt-priority", "--cpus", "--version"})
      CHECK_THAT(r.out, Contains(opt));
    CHECK_THAT(r.out, Contains("DDS domain id (0-232)"));
    CHECK_THAT(r.out, Contains("{realtime,lockstep}"));
  }
  const Run rec = run("recorder", {"--help"});
  CHECK_THAT(rec.out, Contains("--output DIR") && Contains("--seconds TIME") &&
                          Contains("[s, ms, us, min, h]"));
}

TEST_CASE("cli: every service prints its version", "[integration][cli]") {
  for (const auto& s : kServices) {
    INFO(s);
    const Run r = run(s, {"--version"});
    CHECK(r.code == 0);
    CHECK_THAT(r.out, Contains(s + " ") && Contains("."));
  }
}

TEST_CASE("cli: a service refuses a misspelt option and a bad --domain, naming it (exit 2)",
          "[integration][cli]") {
  for (const auto& s : kServices) {
    INFO(s);
    const std::string cfg = deploy() + "/services/" + s + ".pbtxt";
    const Run typo = run(s, {"--config", cfg, "--domian", "5"});
    CHECK(typo.code == 2);
    CHECK(typo.out.empty());
    CHECK_THAT(typo.err, Contains("unknown option '--domian'; did you mean '--domain'?"));
    for (const std::string bad : {"-5", "5x", "233"}) {
      const Run d = run(s, {"--config", cfg, "--domain", bad});
      CHECK(d.code == 2);
      CHECK_THAT(d.err,
                 Contains(fmt::format("{}: --domain: '{}'", s, bad)) && Contains("0 to 232"));
    }
    const Run prio = run(s, {"--config", cfg, "--rt-priority", "0"});
    CHECK(prio.code == 2);
    CHECK_THAT(prio.err, Contains("--rt-priority") && Contains("1 to 99"));
    const Run clock = run(s, {"--config", cfg, "--clock", "wall"});
    CHECK(clock.code == 2);
    CHECK_THAT(clock.err, Contains("--clock") && Contains("{realtime,lockstep}"));
    const Run none = run(s, {});
    CHECK(none.code == 2);
    CHECK_THAT(none.err, Contains("--config is required"));
  }
  const Run m1 = run("recorder", {"--config", deploy() + "/services/recorder.pbtxt", "--domain",
                                  "-1", "--output", "/nonexistent/rec"});
  CHECK(m1.code == 2);
  CHECK_THAT(m1.err, Contains("recorder: --domain: '-1'"));
}

TEST_CASE("cli: hexapod-run --help, --version and its refusals", "[integration][cli]") {
  const Run h = run("hexapod-run", {"--help"});
  CHECK(h.code == 0);
  CHECK(h.err.empty());
  for (const char* opt : {"--domain", "--log-dir", "--clock", "--profile", "--hold", "--log-level",
                          "--no-cpu-plan", "--no-demo", "--version"})
    CHECK_THAT(h.out, Contains(opt));
  const Run v = run("hexapod-run", {"--version"});
  CHECK(v.code == 0);
  CHECK_THAT(v.out, Contains("hexapod-run "));

  struct Case {
    std::vector<std::string> args;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{"--hodl", "10s"}, "unknown option '--hodl'; did you mean '--hold'?"},
      {{"--domain", "-5"}, "--domain: '-5' is not a DDS domain id"},
      {{"--domain", "12a"}, "--domain: '12a' is not a DDS domain id"},
      {{"--hold", "1m"}, "--hold: '1m': 'm' is a length unit, expected a time"},
      {{"--hold", "10"}, "--hold: '10': missing unit, expected a time with a unit (s, ms"},
      {{"--clock", "rt"}, "--clock: rt not in {auto,realtime,lockstep}"},
      {{"--hold", "10s", "--no-demo"}, "--hold excludes --no-demo"},
  };
  for (const auto& c : cases) {
    INFO(c.args.front() << " " << c.args.back());
    const Run r = run("hexapod-run", c.args);
    CHECK(r.code == 2);
    CHECK(r.out.empty());
    CHECK_THAT(r.err, Contains("hexapod-run: " + c.says));
  }
}

TEST_CASE("cli: hexapod-bench subcommands keep the convention", "[integration][cli]") {
  const Run h = run("hexapod-bench", {"--help"});
  CHECK(h.code == 0);
  CHECK_THAT(h.out, Contains("fk") && Contains("closed-loop") && Contains("realtime") &&
                        Contains("trajectory") && Contains("recorder") && Contains("faults"));
  const Run t = run("hexapod-bench", {"trajetory"});
  CHECK(t.code == 2);
  CHECK_THAT(t.err, Contains("did you mean 'trajectory'?"));
  const Run s = run("hexapod-bench", {"realtime", "--seconds", "60"});
  CHECK(s.code == 2);
  CHECK_THAT(s.err, Contains("--seconds: '60': missing unit"));
  const Run e = run("hexapod-bench", {"closed-loop", "--elevation", "30"});
  CHECK(e.code == 2);
  CHECK_THAT(e.err, Contains("--elevation: '30': missing unit") && Contains("deg"));
  const Run d = run("hexapod-bench", {"recorder", "--domain", "232"});
  CHECK(d.code == 2);
  CHECK_THAT(d.err, Contains("--domain"));
  const Run rh = run("hexapod-bench", {"recorder", "--help"});
  CHECK(rh.code == 0);
  CHECK_THAT(rh.out, !Contains("--child-burst"));  // the burst child's options are internal
  // A misspelt scenario names the closest one, before anything starts.
  const Run f = run("hexapod-bench", {"faults", "--only", "sensr_stuck"});
  CHECK(f.code == 2);
  CHECK_THAT(f.err, Contains("unknown scenario 'sensr_stuck'") && Contains("sensor_stuck"));
  const Run fs = run("hexapod-bench", {"faults", "--speed", "1"});
  CHECK(fs.code == 2);
  CHECK_THAT(fs.err, Contains("--speed: '1': missing unit"));
}
