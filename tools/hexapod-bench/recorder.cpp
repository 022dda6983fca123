// hexapod-bench recorder: the recorder on the running system (1 kHz, real-time clock), then a
// burst.
//   hexapod-bench recorder [--seconds N (600)] [--burst-seconds S (10, 0: no burst)]
//                          [--domain D (158; the burst uses D+1)] [--profile XML] [--keep]
//                          [--gettid-cache on|off (default: as deployed)]
// Load: the real system. build/bin/recorder (deploy/services/recorder.pbtxt) is started first,
// then build/bin/hexapod-run --clock realtime --hold N (every service of the closed loop as its
// own process, the loop enabled and held, hexapod-run's own monitor participant included), with
// the system's QoS file (deploy/qos/single_host.xml, or --profile). The measuring window runs
// from hexapod-run's "enable" to its summary (the hold); the recorder's CPU use is utime+stime
// from /proc/<pid>/stat over the wall time of that window (per thread too), and over its whole
// life (wait4) for reference. Afterwards the files are read back and every writer's sequence
// numbers checked: gaps = jumps between a writer's first and last recorded sample.
// head_missed = sequence numbers a writer had published before the recorder matched it (the
// loop topics are volatile: the first samples of a service that starts after the recorder went
// out before discovery completed); they are not gaps.
// Burst: one reliable keep-all writer (deploy/qos/recorder.xml replay.writer) publishing
// SensorLengths samples as fast as it can; record rate = recorded / publishing time.
// --gettid-cache: the recorder runs from a copy of its deployed config with gettid_cache set
// (for the A/B of services/recorder/README.md). The load average before and after goes with
// the figures: the machine is shared.
// Last line: {"writers", "samples", "gaps", "recorder_cpu_fraction", "burst_rate_per_s",
// "burst_lost", "gettid_cache", "loadavg_before", "loadavg_after", ...}.
// ~500 lines, one file: the process helpers, the burst child, the read-back and the summary are
// this subcommand's alone and read top to bottom in the order they run.
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <hexapod/idl/SensorLengthsPubSubTypes.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "bench.hpp"
#include "hexapod/telemetry/gaps.hpp"
#include "hexapod/telemetry/reader.hpp"

namespace hexapod::bench {

namespace {

namespace fs = std::filesystem;
namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

std::uint64_t wallNs() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

fs::path selfExe() { return fs::read_symlink("/proc/self/exe"); }

// The source tree: the first parent of the executable holding deploy/qos/recorder.xml.
fs::path sourceDir() {
  for (fs::path p = selfExe().parent_path(); !p.empty() && p != p.root_path();
       p = p.parent_path()) {
    if (fs::exists(p / "deploy" / "qos" / "recorder.xml")) return p;
  }
  throw std::runtime_error("cannot find the source tree (deploy/qos/recorder.xml) above " +
                           selfExe().string());
}

// fork/exec with stdout+stderr to `log`; the child gets SIGTERM if the bench dies.
pid_t spawn(const std::vector<std::string>& argv, const std::string& log) {
  if (!fs::exists(argv[0])) throw std::runtime_error(argv[0] + " not found: build it first");
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);
    FILE* f = std::fopen(log.c_str(), "w");
    if (f) {
      ::dup2(::fileno(f), 1);
      ::dup2(::fileno(f), 2);
    }
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    ::execv(a[0], a.data());
    ::_exit(127);
  }
  return pid;
}

// Exit code (128+signal if killed); `cpu_s` = the child's user+system CPU over its life.
// SIGKILL after `timeout_s` (a child that hangs must not hang the benchmark).
int waitFor(pid_t pid, double* cpu_s = nullptr, double timeout_s = 60) {
  int status = 0;
  struct rusage ru {};
  const auto until = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (::wait4(pid, &status, WNOHANG, &ru) == 0) {
    if (Clock::now() > until) {
      fmt::print(stderr, "bench recorder: pid {} did not exit within {:.0f} s: SIGKILL\n",
                 static_cast<int>(pid), timeout_s);
      ::kill(pid, SIGKILL);
      ::wait4(pid, &status, 0, &ru);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (cpu_s) {
    *cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
             1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

bool exited(pid_t pid, int* rc) {
  int status = 0;
  if (::waitpid(pid, &status, WNOHANG) != pid) return false;
  *rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return true;
}

// utime+stime (s) of a /proc/.../stat file; `comm` gets the name between the parentheses.
double statCpu(const std::string& stat_file, std::string* comm = nullptr) {
  std::ifstream in(stat_file);
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto open = s.find('('), close = s.rfind(')');
  if (open == std::string::npos || close == std::string::npos) return 0.0;
  if (comm) *comm = s.substr(open + 1, close - open - 1);
  std::istringstream rest(s.substr(close + 2));
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {  // fields 14, 15 (1-based) are utime, stime
    if (i == 14) utime = std::stoull(field);
    if (i == 15) stime = std::stoull(field);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

double cpuSeconds(pid_t pid) { return statCpu("/proc/" + std::to_string(pid) + "/stat"); }

// CPU seconds per thread (tid -> {name, s}).
std::map<int, std::pair<std::string, double>> threadCpu(pid_t pid) {
  std::map<int, std::pair<std::string, double>> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc/" + std::to_string(pid) + "/task", ec)) {
    std::string comm;
    const double s = statCpu((e.path() / "stat").string(), &comm);
    out[std::stoi(e.path().filename().string())] = {comm, s};
  }
  return out;
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// ------------------------------------------------------------------ burst publisher (child)

struct BurstWriter : fdds::DataWriterListener {
  std::atomic<int> matched{0};
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    matched = s.current_count;
  }
};

int runBurstPublisher(const std::map<std::string, std::string>& a) {
  const int domain = std::stoi(a.at("--domain"));
  const double seconds = std::stod(a.at("--seconds"));
  const fs::path src = sourceDir();
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  const std::string xml = (src / "deploy/qos/recorder.xml").string();
  if (factory->load_XML_profiles_file(xml) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("cannot load " + xml);
  fdds::DomainParticipantQos pq;
  factory->get_participant_qos_from_profile("recorder.participant", pq);
  pq.name("bench-burst");
  auto* participant = factory->create_participant(domain, pq);
  if (!participant) throw std::runtime_error("cannot create participant");
  auto* publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::TypeSupport ts(new hexapod::msg::SensorLengthsPubSubType());
  ts.register_type(participant);
  auto* topic =
      participant->create_topic("bench/Burst", ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  BurstWriter listener;
  auto* writer = topic
                     ? publisher->create_datawriter_with_profile(topic, "replay.writer", &listener)
                     : nullptr;
  if (!writer) throw std::runtime_error("cannot create the burst writer (replay.writer)");
  const auto wait_end = Clock::now() + std::chrono::seconds(30);
  while (listener.matched == 0 && Clock::now() < wait_end)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (listener.matched == 0)
    throw std::runtime_error("burst: the recorder did not match within 30 s");
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  hexapod::msg::SensorLengths sample;
  std::uint64_t n = 0, sent = 0, failed = 0;
  const auto t0 = Clock::now();
  const auto end =
      t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  while (Clock::now() < end) {
    ++n;
    const std::uint64_t now = wallNs();
    sample.header().source_seq(n);
    sample.header().source_time_ns(now);
    sample.header().publish_time_ns(now);
    for (int i = 0; i < 6; ++i)
      sample.length_m()[i] = 1.37 + 1e-6 * std::sin(1e-3 * static_cast<double>(n) + i);
    writer->write(&sample) ? ++sent : ++failed;
  }
  const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
  writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0));
  std::ofstream(a.at("--result")) << secs << ' ' << sent << ' ' << failed << "\n";
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return 0;
}

// ------------------------------------------------------------------ reading the recording

struct WriterTally {
  std::string topic;
  bool reliable = false;
};

struct Recorded {
  std::uint64_t samples = 0, gaps = 0, missing = 0, head_missed = 0, read_issues = 0;
  std::uint64_t ev_gap = 0, ev_lost = 0, ev_dropped = 0;  // the recorder's own events
  telemetry::GapTracker seq;
  std::map<std::string, WriterTally> writers;  // guid -> topic (writers with samples)
};

Recorded readRecording(const std::string& dir) {
  Recorded r;
  std::map<std::string, bool> reliable;  // guid -> reliable, from discovery events / headers
  for (const auto& f : telemetry::listSegments(dir)) {
    telemetry::SegmentReader rd(f);
    telemetry::pb::Record rec;
    while (rd.next(rec)) {
      if (rec.has_sample()) {
        const auto& s = rec.sample();
        ++r.samples;
        r.seq.observe(s.writer_guid(), s.sequence());
        r.writers[s.writer_guid()].topic = s.topic();
      } else if (rec.has_header()) {
        for (const auto& w : rec.header().writers()) reliable[w.guid()] = w.reliable();
      } else if (rec.has_event()) {
        const auto& e = rec.event();
        if (e.kind() == telemetry::pb::Event::GAP) r.ev_gap += e.count();
        if (e.kind() == telemetry::pb::Event::SAMPLE_LOST) r.ev_lost += e.count();
        if (e.kind() == telemetry::pb::Event::DROPPED) r.ev_dropped += e.count();
        if (e.kind() == telemetry::pb::Event::WRITER_DISCOVERED)
          reliable[e.writer().guid()] = e.writer().reliable();
      }
    }
    r.read_issues += rd.issues().size();
  }
  for (auto& [g, w] : r.writers) w.reliable = reliable.count(g) && reliable[g];
  r.gaps = r.seq.totalGaps();
  r.missing = r.seq.totalMissing();
  for (const auto& [g, st] : r.seq.writers()) r.head_missed += st.first > 1 ? st.first - 1 : 0;
  return r;
}

// ------------------------------------------------------------------ parent

double loadAverage() {
  double one = -1;
  std::ifstream("/proc/loadavg") >> one;
  return one;
}

// The recorder's config: the deployed one, or (gettid "on"/"off") a copy in `work` with its
// relative paths made absolute and gettid_cache set.
fs::path recorderConfig(const fs::path& work, const std::string& gettid) {
  const fs::path deploy = sourceDir() / "deploy";
  if (gettid.empty()) return deploy / "services" / "recorder.pbtxt";
  std::ifstream in(deploy / "services" / "recorder.pbtxt");
  std::string text, line;
  while (std::getline(in, line)) {
    if (line.rfind("gettid_cache:", 0) == 0) continue;
    for (std::size_t at = line.find("\"../"); at != std::string::npos;
         at = line.find("\"../", at + 1))
      line.replace(at, 4, "\"" + deploy.string() + "/");
    text += line + "\n";
  }
  const fs::path copy = work / "recorder.pbtxt";
  std::ofstream(copy) << text << "gettid_cache: " << (gettid == "on" ? "true" : "false") << "\n";
  return copy;
}

struct LoadResult {
  Recorded rec;
  double window_s = 0, window_cpu_s = 0, life_s = 0, life_cpu_s = 0;
  int recorder_rc = -1, run_rc = -1;
  bool enabled = false;
  std::string run_summary;
  std::vector<std::pair<std::string, double>>
      threads;  // name, CPU s in the window (summed by name)
};

LoadResult runSystem(const fs::path& dir, double seconds, int domain, const std::string& profile,
                     const fs::path& config) {
  const fs::path src = sourceDir();
  const fs::path bin = selfExe().parent_path();
  fs::create_directories(dir);
  LoadResult res;
  const auto life0 = Clock::now();
  const pid_t rec = spawn({(bin / "recorder").string(), "--config", config.string(), "--domain",
                           std::to_string(domain), "--output", (dir / "rec").string()},
                          (dir / "recorder.log").string());
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  std::vector<std::string> run_cmd = {(bin / "hexapod-run").string(),
                                      "--domain",
                                      std::to_string(domain),
                                      "--clock",
                                      "realtime",
                                      "--hold",
                                      std::to_string(seconds),
                                      "--log-dir",
                                      (dir / "system").string()};
  if (!profile.empty()) run_cmd.insert(run_cmd.end(), {"--profile", profile});
  const fs::path run_out = dir / "hexapod-run.out";
  const pid_t run = spawn(run_cmd, run_out.string());

  // Window: from hexapod-run's enable (completed or not) to its summary.
  enum { kStarting, kHolding, kDone } phase = kStarting;
  Clock::time_point w0{}, w1{};
  double cpu0 = 0, cpu1 = 0;
  std::map<int, std::pair<std::string, double>> th0, th1;
  const auto give_up = Clock::now() + std::chrono::duration<double>(seconds + 120);
  while (phase != kDone) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const std::string out = slurp(run_out);
    if (phase == kStarting && out.find("enable: ") != std::string::npos) {
      res.enabled = out.find("enable: completed") != std::string::npos;
      th0 = threadCpu(rec);
      cpu0 = cpuSeconds(rec);
      w0 = Clock::now();
      phase = kHolding;
      fmt::print("recorder bench: loop {}, holding {:.0f} s\n",
                 res.enabled ? "enabled" : "NOT enabled (brake mode)", seconds);
      std::fflush(stdout);
    }
    const bool summary = out.find("hexapod-run summary") != std::string::npos;
    if (summary || exited(run, &res.run_rc) || Clock::now() > give_up) {
      if (phase == kHolding) {
        cpu1 = cpuSeconds(rec);
        th1 = threadCpu(rec);
        w1 = Clock::now();
      }
      if (summary) res.run_summary = out.substr(out.find("hexapod-run summary"));
      phase = kDone;
    }
  }
  if (res.run_rc < 0) {
    const auto until = Clock::now() + std::chrono::seconds(30);
    while (!exited(run, &res.run_rc) && Clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (res.run_rc < 0) {
      ::kill(run, SIGTERM);
      res.run_rc = waitFor(run);
    }
  }
  std::this_thread::sleep_for(
      std::chrono::milliseconds(1000));  // last samples and writer removals reach the disk
  ::kill(rec, SIGTERM);
  res.recorder_rc = waitFor(rec, &res.life_cpu_s);
  res.life_s = std::chrono::duration<double>(Clock::now() - life0).count();
  if (w1 > w0) {
    res.window_s = std::chrono::duration<double>(w1 - w0).count();
    res.window_cpu_s = cpu1 - cpu0;
    std::map<std::string, double> by_name;
    for (const auto& [tid, t] : th1)
      by_name[t.first] += t.second - (th0.count(tid) ? th0[tid].second : 0.0);
    for (const auto& [name, s] : by_name) res.threads.emplace_back(name, s);
    std::sort(res.threads.begin(), res.threads.end(),
              [](auto& x, auto& y) { return x.second > y.second; });
  }
  res.rec = readRecording((dir / "rec").string());
  return res;
}

struct BurstResult {
  double seconds = 0, cpu_fraction = 0;
  std::uint64_t sent = 0, failed = 0, recorded = 0, lost = 0;
  int recorder_rc = -1;
};

BurstResult runBurst(const fs::path& dir, double seconds, int domain, const fs::path& config) {
  const fs::path src = sourceDir();
  const fs::path bin = selfExe().parent_path();
  fs::create_directories(dir);
  const pid_t rec = spawn({(bin / "recorder").string(), "--config", config.string(), "--domain",
                           std::to_string(domain), "--output", (dir / "rec").string()},
                          (dir / "recorder.log").string());
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const auto t0 = Clock::now();
  const double cpu0 = cpuSeconds(rec);
  const pid_t pub =
      spawn({selfExe().string(), "recorder", "--child-burst", "--domain", std::to_string(domain),
             "--seconds", std::to_string(seconds), "--result", (dir / "burst.result").string()},
            (dir / "burst.log").string());
  const int prc = waitFor(pub);
  if (prc != 0)
    fmt::print(stderr, "bench recorder: burst publisher exited {} (see {})\n", prc,
               (dir / "burst.log").c_str());
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  BurstResult b;
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  b.cpu_fraction = wall > 0 ? (cpuSeconds(rec) - cpu0) / wall : 0.0;
  ::kill(rec, SIGTERM);
  b.recorder_rc = waitFor(rec);
  std::ifstream(dir / "burst.result") >> b.seconds >> b.sent >> b.failed;
  const Recorded r = readRecording((dir / "rec").string());
  for (const auto& [g, w] : r.writers) {
    if (w.topic == "bench/Burst") b.recorded += r.seq.writers().at(g).received;
  }
  b.lost = (b.sent > b.recorded ? b.sent - b.recorded : 0) + r.missing;
  return b;
}

}  // namespace

int recorder(const Args& args) {
  std::map<std::string, std::string> a;
  bool burst_child = false, keep = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--child-burst")
      burst_child = true;
    else if (args[i] == "--keep")
      keep = true;
    else if (i + 1 < args.size() && args[i].rfind("--", 0) == 0)
      a[args[i]] = args[i + 1], ++i;
    else
      throw std::invalid_argument(
          "bad argument " + args[i] +
          " (--seconds N --burst-seconds S --domain D --profile XML --keep --gettid-cache on|off)");
  }
  if (burst_child) return runBurstPublisher(a);
  for (const auto& [k, v] : a) {
    if (k != "--seconds" && k != "--burst-seconds" && k != "--domain" && k != "--profile" &&
        k != "--gettid-cache")
      throw std::invalid_argument(
          "unknown option " + k +
          " (--seconds N --burst-seconds S --domain D --profile XML --keep --gettid-cache on|off)");
  }
  const std::string gettid = a.count("--gettid-cache") ? a["--gettid-cache"] : "";
  if (!gettid.empty() && gettid != "on" && gettid != "off")
    throw std::invalid_argument("--gettid-cache must be on or off, not " + gettid);
  const double seconds = a.count("--seconds") ? std::stod(a["--seconds"]) : 600.0;
  const double burst_s = a.count("--burst-seconds") ? std::stod(a["--burst-seconds"]) : 10.0;
  const int domain = a.count("--domain") ? std::stoi(a["--domain"]) : 158;
  const std::string profile = a.count("--profile") ? fs::absolute(a["--profile"]).string() : "";
  if (!(seconds > 0)) throw std::invalid_argument("--seconds must be > 0");
  if (domain < 0 || domain > 231)
    throw std::invalid_argument("--domain must be within 0..231 (the burst uses D+1)");
  const fs::path work =
      fs::temp_directory_path() / ("hexapod-bench-recorder-" + std::to_string(::getpid()));
  fs::create_directories(work);
  const fs::path config = recorderConfig(work, gettid);
  const double load_before = loadAverage();

  fmt::print(
      "recorder bench: the running system (hexapod-run --clock realtime --hold {:.0f}, QoS {}) + "
      "build/bin/recorder, domain {}; files in {}\n",
      seconds, profile.empty() ? "deploy/qos/single_host.xml" : profile.c_str(), domain,
      work.c_str());
  std::fflush(stdout);
  const LoadResult L = runSystem(work / "load", seconds, domain, profile, config);
  fmt::print("{}", L.run_summary.c_str());
  std::map<std::string, std::tuple<int, std::uint64_t, std::uint64_t, std::uint64_t, bool>>
      topics;  // writers, samples, gaps, head
  for (const auto& [g, w] : L.rec.writers) {
    const auto& st = L.rec.seq.writers().at(g);
    auto& t = topics[w.topic];
    std::get<0>(t) += 1;
    std::get<1>(t) += st.received;
    std::get<2>(t) += st.gaps;
    std::get<3>(t) += st.first > 1 ? st.first - 1 : 0;
    std::get<4>(t) = std::get<4>(t) || w.reliable;
  }
  fmt::print("  {:<28} {:>7} {:>10} {:>6} {:>11} {}\n", "topic", "writers", "samples", "gaps",
             "head_missed", "writer QoS");
  for (const auto& [name, t] : topics) {
    fmt::print("  {:<28} {:7} {:10} {:6} {:11} {}\n", name.c_str(), std::get<0>(t),
               (unsigned long long)std::get<1>(t), (unsigned long long)std::get<2>(t),
               (unsigned long long)std::get<3>(t), std::get<4>(t) ? "reliable" : "best effort");
  }
  const double cpu_fraction = L.window_s > 0 ? L.window_cpu_s / L.window_s : 0.0;
  fmt::print("recorder threads, CPU in the window (% of one core):");
  for (const auto& [name, s] : L.threads) {
    if (s > 0.005 * L.window_s) fmt::print(" {} {:.1f}", name.c_str(), 100 * s / L.window_s);
  }
  fmt::print(
      "\nload: {} writers, {} samples, {} gaps ({} missing), head missed {}; recorder "
      "events: "
      "GAP {}, SAMPLE_LOST {}, DROPPED {}; read issues {}; recorder CPU {:.1f} s over {:.1f} s "
      "= {:.1f} % "
      "of one core (whole life {:.1f} s / {:.1f} s = {:.1f} %); recorder exit {}, hexapod-run exit "
      "{}\n",
      L.rec.writers.size(), (unsigned long long)L.rec.samples, (unsigned long long)L.rec.gaps,
      (unsigned long long)L.rec.missing, (unsigned long long)L.rec.head_missed,
      (unsigned long long)L.rec.ev_gap, (unsigned long long)L.rec.ev_lost,
      (unsigned long long)L.rec.ev_dropped, (unsigned long long)L.rec.read_issues, L.window_cpu_s,
      L.window_s, 100 * cpu_fraction, L.life_cpu_s, L.life_s,
      L.life_s > 0 ? 100 * L.life_cpu_s / L.life_s : 0.0, L.recorder_rc, L.run_rc);
  std::fflush(stdout);

  BurstResult B;
  if (burst_s > 0) {
    B = runBurst(work / "burst", burst_s, domain + 1, config);
    fmt::print(
        "burst: one reliable keep-all writer as fast as it can for {:.1f} s: {} published ({} "
        "refused), "
        "{} recorded ({:.0f} /s), lost {}, recorder CPU {:.1f} %, recorder exit {}\n",
        B.seconds, (unsigned long long)B.sent, (unsigned long long)B.failed,
        (unsigned long long)B.recorded, B.seconds > 0 ? B.recorded / B.seconds : 0.0,
        (unsigned long long)B.lost, 100 * B.cpu_fraction, B.recorder_rc);
  }
  const double load_after = loadAverage();
  if (!keep) fs::remove_all(work);
  bool loop_reliable = false;
  for (const auto& [g, w] : L.rec.writers)
    loop_reliable |= w.topic == "hexapod/SensorLengths" && w.reliable;
  printResult({{"writers", L.rec.writers.size()},
               {"samples", L.rec.samples},
               {"gaps", L.rec.gaps},
               {"missing", L.rec.missing},
               {"head_missed", L.rec.head_missed},
               {"recorder_cpu_fraction", cpu_fraction},
               {"recorder_cpu_fraction_life", L.life_s > 0 ? L.life_cpu_s / L.life_s : 0.0},
               {"burst_rate_per_s", B.seconds > 0 ? B.recorded / B.seconds : 0.0},
               {"burst_lost", B.lost},
               {"seconds", L.window_s},
               {"enabled", L.enabled},
               {"load", "system"},
               {"loop_reliable", loop_reliable},
               {"gettid_cache", gettid.empty() ? std::string("deployed") : gettid},
               {"loadavg_before", load_before},
               {"loadavg_after", load_after}});
  return (L.recorder_rc == 0 && L.enabled) ? 0 : 1;
}

}  // namespace hexapod::bench
