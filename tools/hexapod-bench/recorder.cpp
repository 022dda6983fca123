// hexapod-bench recorder: the recorder under a realistic 1 kHz load, then a burst.
//   hexapod-bench recorder [--seconds N (600)] [--burst-seconds S (10)] [--qos project|reliable]
//                          [--domain D (170)] [--keep]
// Load: synthetic publisher processes (one per service of the closed loop, the project's topic
// names and generated IDL types, 1 kHz loop topics + 10 Hz Health), NOT the real simulation.
// --qos project (default): the loop topics with deploy/qos/single_host.xml's loop.writer (best
// effort, as the services publish them) and Health with health.writer; reliable: every topic with
// deploy/qos/recorder.xml's replay.writer (reliable, keep-all). The burst is always reliable. The recorder runs as its own process (build/bin/recorder); its CPU use
// is utime+stime from /proc/<pid>/stat over the wall time of the run. Afterwards the files are
// read back and every writer's sequence numbers checked against what it published.
// Last line: {"writers", "samples", "gaps", "recorder_cpu_fraction", "burst_rate_per_s",
// "burst_lost", ...}.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <hexapod/idl/ActuatorCommandPubSubTypes.h>
#include <hexapod/idl/ActuatorFeedbackPubSubTypes.h>
#include <hexapod/idl/HealthPubSubTypes.h>
#include <hexapod/idl/PlatformStatePubSubTypes.h>
#include <hexapod/idl/SensorLengthsPubSubTypes.h>
#include <hexapod/idl/SetpointPubSubTypes.h>
#include <hexapod/idl/SimPubSubTypes.h>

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
                                        std::chrono::system_clock::now().time_since_epoch()).count());
}

fs::path selfExe() { return fs::read_symlink("/proc/self/exe"); }

// The source tree: the first parent of the executable holding deploy/qos/recorder.xml.
fs::path sourceDir() {
  for (fs::path p = selfExe().parent_path(); !p.empty() && p != p.root_path(); p = p.parent_path()) {
    if (fs::exists(p / "deploy" / "qos" / "recorder.xml")) return p;
  }
  throw std::runtime_error("cannot find the source tree (deploy/qos/recorder.xml) above " + selfExe().string());
}

pid_t spawn(const std::vector<std::string>& argv, const std::string& log) {
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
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

int waitFor(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

double cpuSeconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = s.rfind(')');
  if (close == std::string::npos) return 0.0;
  std::istringstream rest(s.substr(close + 2));
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {  // fields 14, 15 (1-based) are utime, stime
    if (i == 14) utime = std::stoull(field);
    if (i == 15) stime = std::stoull(field);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

// ------------------------------------------------------------------ publisher child

struct AnyWriter : fdds::DataWriterListener {
  std::string topic;
  fdds::DataWriter* writer = nullptr;
  std::uint64_t sent = 0, failed = 0;
  std::atomic<int> matched{0};
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    matched = s.current_count;
  }
  virtual bool publish(std::uint64_t n) = 0;
  ~AnyWriter() override = default;
};

template <class T, class PS>
struct TypedWriter : AnyWriter {
  T sample;
  bool publish(std::uint64_t n) override {
    const std::uint64_t now = wallNs();
    if constexpr (requires { sample.header(); }) {
      sample.header().source_seq(n);
      sample.header().source_time_ns(now);
      sample.header().publish_time_ns(now);
    }
    if constexpr (requires { sample.length_m(); }) {
      for (int i = 0; i < 6; ++i) sample.length_m()[i] = 1.37 + 1e-6 * std::sin(1e-3 * n + i);
    }
    if constexpr (requires { sample.force_n(); }) {
      for (int i = 0; i < 6; ++i) sample.force_n()[i] = 8000.0 + 10.0 * std::cos(1e-3 * n + i);
    }
    if constexpr (requires { sample.counter(); }) {
      sample.counter(n);
      sample.publish_time_ns(now);
      sample.state(hexapod::msg::STATE_ENABLED);
      sample.loop_rate_hz(1000.0);
    }
    const bool ok = writer->write(&sample);
    ok ? ++sent : ++failed;
    return ok;
  }
};

struct Child {
  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  std::vector<std::unique_ptr<AnyWriter>> loop;
  std::unique_ptr<AnyWriter> health;

  template <class T, class PS>
  std::unique_ptr<AnyWriter> make(const std::string& topic_name, const std::string& profile) {
    fdds::TypeSupport ts(new PS());
    if (participant->find_type(ts.get_type_name()).empty()) ts.register_type(participant);
    auto* topic = participant->create_topic(topic_name, ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    auto w = std::make_unique<TypedWriter<T, PS>>();
    w->topic = topic_name;
    w->writer = topic ? publisher->create_datawriter_with_profile(topic, profile, w.get()) : nullptr;
    if (!w->writer) throw std::runtime_error("cannot create writer " + topic_name + " (" + profile + ")");
    if constexpr (requires { w->sample.service(); }) w->sample.service("bench");
    return w;
  }
};

int runPublisher(const std::map<std::string, std::string>& a) {
  const std::string role = a.at("--role");
  const int domain = std::stoi(a.at("--domain"));
  const double seconds = std::stod(a.at("--seconds"));
  const bool project_qos = a.at("--qos") == "project";
  const fs::path src = sourceDir();
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  for (const char* f : {"deploy/qos/recorder.xml", "deploy/qos/single_host.xml"}) {
    if (fs::exists(src / f) && factory->load_XML_profiles_file((src / f).string()) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot load " + (src / f).string());
    }
  }
  fdds::DomainParticipantQos pq;
  factory->get_participant_qos_from_profile("recorder.participant", pq);
  pq.name("bench-" + role);
  Child c;
  c.participant = factory->create_participant(domain, pq);
  if (!c.participant) throw std::runtime_error("cannot create participant");
  c.publisher = c.participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  const std::string loop_profile = project_qos ? "loop.writer" : "replay.writer";
  const std::string health_profile = project_qos ? "health.writer" : "replay.writer";
  using namespace hexapod::msg;
  if (role == "encoder_io" || role == "burst") c.loop.push_back(c.make<SensorLengths, SensorLengthsPubSubType>(
      role == "burst" ? "bench/Burst" : "hexapod/SensorLengths", role == "burst" ? "replay.writer" : loop_profile));
  if (role == "state_estimator") c.loop.push_back(c.make<PlatformState, PlatformStatePubSubType>("hexapod/PlatformState", loop_profile));
  if (role == "controller") c.loop.push_back(c.make<ActuatorCommand, ActuatorCommandPubSubType>("hexapod/ActuatorCommand", loop_profile));
  if (role == "actuator_io") c.loop.push_back(c.make<ActuatorFeedback, ActuatorFeedbackPubSubType>("hexapod/ActuatorFeedback", loop_profile));
  if (role == "trajectory_planner") c.loop.push_back(c.make<Setpoint, SetpointPubSubType>("hexapod/Setpoint", loop_profile));
  if (role == "hexapod_sim") {
    c.loop.push_back(c.make<SimSensorReadings, SimSensorReadingsPubSubType>("hexapod/sim/SensorReadings", loop_profile));
    c.loop.push_back(c.make<SimActuatorStatus, SimActuatorStatusPubSubType>("hexapod/sim/ActuatorStatus", loop_profile));
    c.loop.push_back(c.make<SimTruth, SimTruthPubSubType>("hexapod/sim/Truth", loop_profile));
  }
  if (role != "burst") c.health = c.make<Health, HealthPubSubType>("hexapod/Health", health_profile);
  // Start once the recorder's readers matched.
  const auto wait_end = Clock::now() + std::chrono::seconds(30);
  auto matched = [&] {
    for (auto& w : c.loop) if (w->matched == 0) return false;
    return !c.health || c.health->matched > 0;
  };
  while (!matched() && Clock::now() < wait_end) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (!matched()) throw std::runtime_error(role + ": the recorder did not match within 30 s");
  const auto t0 = Clock::now();
  const auto end = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  std::uint64_t n = 0;
  if (role == "burst") {
    while (Clock::now() < end) c.loop[0]->publish(++n);
  } else {
    for (auto next = t0; next < end; next += std::chrono::milliseconds(1)) {
      std::this_thread::sleep_until(next);
      ++n;
      for (auto& w : c.loop) w->publish(n);
      if (n % 100 == 1) c.health->publish(n / 100 + 1);
    }
  }
  const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
  for (auto& w : c.loop) w->writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0));
  if (c.health) c.health->writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0));
  std::ofstream out(a.at("--result"));
  out << "seconds " << secs << "\n";
  for (auto& w : c.loop) out << "topic " << w->topic << ' ' << w->sent << ' ' << w->failed << "\n";
  if (c.health) out << "topic " << c.health->topic << ' ' << c.health->sent << ' ' << c.health->failed << "\n";
  c.participant->delete_contained_entities();
  factory->delete_participant(c.participant);
  return 0;
}

// ------------------------------------------------------------------ parent

struct Published {
  double seconds = 0;
  std::map<std::string, std::uint64_t> per_topic;  // "Health" summed over processes
  std::uint64_t failed = 0;
};

void readResult(const std::string& file, Published& p) {
  std::ifstream in(file);
  std::string key;
  while (in >> key) {
    if (key == "seconds") {
      double s;
      in >> s;
      p.seconds = std::max(p.seconds, s);
    } else if (key == "topic") {
      std::string t;
      std::uint64_t sent, failed;
      in >> t >> sent >> failed;
      p.per_topic[t] += sent;
      p.failed += failed;
    }
  }
}

struct Recorded {
  std::uint64_t samples = 0, gaps = 0, missing = 0, writers = 0, dropped_events = 0, read_issues = 0;
  std::map<std::string, std::uint64_t> per_topic;
};

Recorded readRecording(const std::string& dir) {
  Recorded r;
  telemetry::GapTracker g;
  std::set<std::string> writers;
  for (const auto& f : telemetry::listSegments(dir)) {
    telemetry::SegmentReader rd(f);
    telemetry::pb::Record rec;
    while (rd.next(rec)) {
      if (rec.has_sample()) {
        ++r.samples;
        ++r.per_topic[rec.sample().topic()];
        g.observe(rec.sample().writer_guid(), rec.sample().sequence());
        writers.insert(rec.sample().writer_guid());
      } else if (rec.has_event() && rec.event().kind() == telemetry::pb::Event::DROPPED) {
        r.dropped_events += rec.event().count();
      }
    }
    r.read_issues += rd.issues().size();
  }
  r.gaps = g.totalGaps();
  r.missing = g.totalMissing();
  r.writers = writers.size();
  return r;
}

struct Run {
  Published pub;
  Recorded rec;
  double recorder_cpu = 0, wall = 0;
  int recorder_rc = 0;
};

Run runOnce(const fs::path& work, const std::string& name, const std::vector<std::string>& roles, double seconds,
            int domain, const std::string& qos) {
  const fs::path src = sourceDir();
  const fs::path bin = selfExe().parent_path();
  const fs::path dir = work / name;
  fs::create_directories(dir);
  const pid_t rec = spawn({(bin / "recorder").string(), "--config", (src / "deploy/services/recorder.pbtxt").string(),
                           "--domain", std::to_string(domain), "--output", (dir / "rec").string()},
                          (dir / "recorder.log").string());
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  Run run;
  const auto t0 = Clock::now();
  const double cpu0 = cpuSeconds(rec);
  std::vector<pid_t> pubs;
  for (const auto& role : roles) {
    pubs.push_back(spawn({selfExe().string(), "recorder", "--child-publisher", "--role", role, "--domain",
                          std::to_string(domain), "--seconds", std::to_string(seconds), "--qos", qos, "--result",
                          (dir / (role + ".result")).string()},
                         (dir / (role + ".log")).string()));
  }
  for (std::size_t i = 0; i < pubs.size(); ++i) {
    const int rc = waitFor(pubs[i]);
    if (rc != 0) std::fprintf(stderr, "bench recorder: publisher %s exited %d (see %s)\n", roles[i].c_str(), rc,
                              (dir / (roles[i] + ".log")).c_str());
    readResult((dir / (roles[i] + ".result")).string(), run.pub);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  run.recorder_cpu = cpuSeconds(rec) - cpu0;
  run.wall = std::chrono::duration<double>(Clock::now() - t0).count();
  ::kill(rec, SIGTERM);
  run.recorder_rc = waitFor(rec);
  run.rec = readRecording((dir / "rec").string());
  return run;
}

}  // namespace

int recorder(const Args& args) {
  std::map<std::string, std::string> a;
  bool child = false, keep = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--child-publisher") child = true;
    else if (args[i] == "--keep") keep = true;
    else if (i + 1 < args.size()) a[args[i]] = args[i + 1], ++i;
    else throw std::invalid_argument("missing value after " + args[i]);
  }
  if (child) return runPublisher(a);
  const double seconds = a.count("--seconds") ? std::stod(a["--seconds"]) : 600.0;
  const double burst_s = a.count("--burst-seconds") ? std::stod(a["--burst-seconds"]) : 10.0;
  const int domain = a.count("--domain") ? std::stoi(a["--domain"]) : 170;
  const std::string qos = a.count("--qos") ? a["--qos"] : "project";
  if (qos != "reliable" && qos != "project") throw std::invalid_argument("--qos must be reliable or project");
  const fs::path work = fs::temp_directory_path() / ("hexapod-bench-recorder-" + std::to_string(::getpid()));
  fs::create_directories(work);

  const std::vector<std::string> roles = {"encoder_io", "state_estimator", "controller", "actuator_io",
                                          "trajectory_planner", "hexapod_sim"};
  std::printf("recorder bench: SYNTHETIC publishers (6 processes standing for the closed-loop services: "
              "8 topics at 1 kHz with the project's types + Health at 10 Hz), not the real simulation\n");
  std::printf("recorder bench: loop QoS %s; %.0f s; recorder = build/bin/recorder, domain %d; files in %s\n",
              qos == "project" ? "deploy/qos/single_host.xml loop.writer (best effort)"
                               : "deploy/qos/recorder.xml replay.writer (reliable, keep all)",
              seconds, domain, work.c_str());
  std::fflush(stdout);
  const Run main = runOnce(work, "load", roles, seconds, domain, qos);
  std::uint64_t published = 0;
  for (const auto& [t, n] : main.pub.per_topic) published += n;
  // Samples a writer published that are not in the files (beyond the sequence gaps: also a lost
  // tail). Health is recorded from the recorder's own writer too, so it is compared as a floor.
  std::uint64_t shortfall = 0;
  for (const auto& [t, n] : main.pub.per_topic) {
    const auto it = main.rec.per_topic.find(t);
    const std::uint64_t got = it == main.rec.per_topic.end() ? 0 : it->second;
    if (n > got) shortfall += n - got;
  }
  for (const auto& [t, n] : main.pub.per_topic) {
    const auto it = main.rec.per_topic.find(t);
    std::printf("  %-30s published %9llu recorded %9llu\n", t.c_str(), (unsigned long long)n,
                (unsigned long long)(it == main.rec.per_topic.end() ? 0 : it->second));
  }
  const double cpu_fraction = main.wall > 0 ? main.recorder_cpu / main.wall : 0.0;
  std::printf("load: %llu writers, %llu samples recorded (the recorder's own Health included) of %llu published, "
              "%llu gaps (%llu missing), "
              "recorder CPU %.1f s over %.1f s = %.1f %% of one core, recorder exit %d, read issues %llu\n",
              (unsigned long long)main.rec.writers, (unsigned long long)main.rec.samples,
              (unsigned long long)published, (unsigned long long)main.rec.gaps,
              (unsigned long long)main.rec.missing, main.recorder_cpu, main.wall, 100 * cpu_fraction,
              main.recorder_rc, (unsigned long long)main.rec.read_issues);
  std::fflush(stdout);

  const Run burst = runOnce(work, "burst", {"burst"}, burst_s, domain - 1, "reliable");
  std::uint64_t bpub = 0;
  for (const auto& [t, n] : burst.pub.per_topic) bpub += n;
  const std::uint64_t brec = burst.rec.per_topic.count("bench/Burst") ? burst.rec.per_topic.at("bench/Burst") : 0;
  const std::uint64_t burst_lost = (bpub > brec ? bpub - brec : 0) + burst.rec.missing;
  const double burst_rate = burst.pub.seconds > 0 ? brec / burst.pub.seconds : 0.0;
  std::printf("burst: one reliable keep-all writer as fast as it can for %.1f s: %llu published, %llu recorded "
              "(%.0f /s), lost %llu, recorder CPU %.1f %%\n",
              burst.pub.seconds, (unsigned long long)bpub, (unsigned long long)brec, burst_rate,
              (unsigned long long)burst_lost, burst.wall > 0 ? 100 * burst.recorder_cpu / burst.wall : 0.0);
  if (!keep) fs::remove_all(work);
  std::printf("{\"writers\": %llu, \"samples\": %llu, \"gaps\": %llu, \"missing\": %llu, \"published\": %llu, "
              "\"recorder_cpu_fraction\": %.4f, \"burst_rate_per_s\": %.0f, \"burst_lost\": %llu, "
              "\"seconds\": %.0f, \"load\": \"synthetic\", \"loop_qos\": \"%s\"}\n",
              (unsigned long long)main.rec.writers, (unsigned long long)main.rec.samples,
              (unsigned long long)main.rec.gaps, (unsigned long long)std::max(main.rec.missing, shortfall),
              (unsigned long long)published, cpu_fraction, burst_rate, (unsigned long long)burst_lost, seconds,
              qos.c_str());
  return 0;
}

}  // namespace hexapod::bench
