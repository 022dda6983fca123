#include "recorder_bench.hpp"

#include "hexapod/telemetry/reader.hpp"
#include "process.hpp"

#include <fmt/core.h>

#include <signal.h>

#include <hexapod/idl/SensorLengthsPubSubTypes.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <thread>

namespace hexapod::bench::rec {

namespace fs = std::filesystem;
namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using namespace proc;

namespace {
struct BurstWriter : fdds::DataWriterListener {
  std::atomic<int> matched{0};
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    matched = s.current_count;
  }
};
}  // namespace

int runBurstPublisher(int domain, double seconds, const std::string& result_file) {
  const fs::path src = sourceDir();
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  const std::string xml = (src / "deploy/qos/recorder.xml").string();
  if (factory->load_XML_profiles_file(xml) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("cannot load " + xml);
  // A copy, not a default construction: GCC 12 flags the constructor, inlined here, with a
  // known -Warray-bounds false positive.
  fdds::DomainParticipantQos pq = fdds::PARTICIPANT_QOS_DEFAULT;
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
  std::ofstream(result_file) << secs << ' ' << sent << ' ' << failed << "\n";
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return 0;
}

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

BurstResult runBurst(const fs::path& dir, double seconds, int domain, const fs::path& config) {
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
             "--seconds", fmt::format("{}s", seconds), "--result", (dir / "burst.result").string()},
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

}  // namespace hexapod::bench::rec
