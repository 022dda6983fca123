// hexapod-log replay: publishes a recording back to DDS, raw payloads under their recorded type
// names (no compile-time types), at the original timing (--speed 1), faster, or as fast as
// possible (--speed 0).
#include <fnmatch.h>

#include <fmt/core.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#include "commands.hpp"
#include "hexapod/telemetry/raw_type.hpp"

namespace hexapod::log {

namespace fdds = eprosima::fastdds::dds;

namespace {

struct TopicOut : fdds::DataWriterListener {
  std::string type;
  bool keyed = false, reliable = true;
  std::uint32_t max_size = 64;
  fdds::DataWriter* writer = nullptr;
  std::uint64_t sent = 0, failed = 0;
  std::atomic<int> matched{0};
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    matched = s.current_count;
  }
};

bool wanted(const std::vector<std::string>& globs, const std::string& topic) {
  if (globs.empty()) return true;
  for (const auto& g : globs) {
    if (::fnmatch(g.c_str(), topic.c_str(), 0) == 0) return true;
  }
  return false;
}

}  // namespace

int replay(const Options& o) {
  if (o.domain < 0 || o.domain > 232) {
    fmt::print(stderr, "hexapod-log replay: --domain N (0..232) is required\n");
    return 2;
  }
  Recording rec(o.path);
  // Pass 1: topics, types, writer QoS.
  std::map<std::string, TopicOut> topics;
  std::map<std::string, bool> writer_reliable;  // by guid
  rec.forEach([&](const pb::Record& r, std::size_t, std::uint64_t) {
    if (r.has_header()) {
      for (const auto& w : r.header().writers()) writer_reliable[w.guid()] = w.reliable();
    } else if (r.has_event() && r.event().has_writer()) {
      writer_reliable[r.event().writer().guid()] = r.event().writer().reliable();
    } else if (r.has_sample()) {
      const auto& s = r.sample();
      if (!wanted(o.topics, s.topic())) return true;
      auto [it, inserted] = topics.try_emplace(s.topic());
      TopicOut& t = it->second;
      if (inserted) {
        t.type = s.type_name();
        t.keyed = telemetry::guidIsKeyedWriter(s.writer_guid());
        auto wr = writer_reliable.find(s.writer_guid());
        t.reliable = wr == writer_reliable.end() ? true : wr->second;
      }
      t.max_size =
          std::max<std::uint32_t>(t.max_size, static_cast<std::uint32_t>(s.payload().size()));
    }
    return true;
  });
  if (topics.empty()) {
    fmt::print(stderr, "hexapod-log replay: nothing to replay in {}\n", o.path.c_str());
    return 1;
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  for (const auto& f : o.profiles) {
    if (factory->load_XML_profiles_file(f) != ReturnCode_t::RETCODE_OK) {
      fmt::print(stderr, "hexapod-log replay: cannot load Fast DDS profiles {}\n", f.c_str());
      return 4;
    }
  }
  fdds::DomainParticipantQos pqos;
  if (factory->get_participant_qos_from_profile("recorder.participant", pqos) !=
      ReturnCode_t::RETCODE_OK) {
    fmt::print(stderr,
               "hexapod-log replay: profile recorder.participant not found (give --profile "
               "deploy/qos/recorder.xml)\n");
    return 4;
  }
  pqos.name("hexapod-log-replay");
  auto* participant = factory->create_participant(static_cast<fdds::DomainId_t>(o.domain), pqos);
  if (!participant) return 4;
  auto* pub = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  for (auto& [name, t] : topics) {
    if (participant->find_type(t.type).empty()) {
      auto* raw = new telemetry::RawPubSubType(t.type, t.keyed, t.max_size);
      // The recorded type travels with the replayed writers, so a recorder of the replay can
      // store it (a type it was built with it knows anyway).
      if (const auto* dec = rec.decoder(t.type)) dec->announceIn(*raw);
      fdds::TypeSupport ts(raw);
      ts.register_type(participant);
    }
    auto* topic = participant->create_topic(name, t.type, fdds::TOPIC_QOS_DEFAULT);
    const std::string profile = t.reliable ? "replay.writer" : "replay.best_effort.writer";
    t.writer = topic ? pub->create_datawriter_with_profile(topic, profile, &t) : nullptr;
    if (!t.writer) {
      fmt::print(stderr, "hexapod-log replay: cannot create writer for {} ({})\n", name.c_str(),
                 t.type.c_str());
      factory->delete_participant(participant);
      return 4;
    }
  }
  // Give subscribers a chance to match before the first sample.
  const auto wait_end =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(o.wait_match_s);
  auto all_matched = [&] {
    for (auto& [n, t] : topics)
      if (t.matched == 0) return false;
    return true;
  };
  while (!all_matched() && std::chrono::steady_clock::now() < wait_end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (auto& [n, t] : topics) {
    if (t.matched == 0)
      fmt::print(stderr, "hexapod-log replay: no subscriber on {} (publishing anyway)\n",
                 n.c_str());
  }
  // Pass 2: publish.
  const auto start = std::chrono::steady_clock::now();
  telemetry::RawSample sample;
  std::uint64_t total = 0;
  rec.forEachSample(
      o.range, [&](const std::string& topic) { return topics.count(topic) > 0; },
      [&](const pb::Sample& s, double t) {
        auto it = topics.find(s.topic());
        if (o.speed > 0) {
          const double from = o.range.from_s > 0 ? o.range.from_s : 0.0;
          std::this_thread::sleep_until(
              start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                          std::chrono::duration<double>((t - from) / o.speed)));
        }
        sample.bytes.assign(s.payload().begin(), s.payload().end());
        if (it->second.writer->write(&sample))
          ++it->second.sent;
        else
          ++it->second.failed;
        ++total;
        return true;
      });
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (auto& [n, t] : topics) {
    if (t.reliable) t.writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
    fmt::print("replayed {:<32} {:<34} {:10} samples{}\n", n, t.type, t.sent,
               t.failed ? " (" + std::to_string(t.failed) + " write failures)" : std::string());
  }
  fmt::print("replay: {} samples in {:.3f} s (speed {})\n", total, secs,
             o.speed > 0 ? std::to_string(o.speed) : std::string("max"));
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return 0;
}

}  // namespace hexapod::log
