// Test publisher for the recorder integration tests and for hexapod-bench recorder:
//   rec_test_pub --domain N --topic NAME --count N [--rate HZ] [--profile XML]
//                [--writer-profile NAME] [--truth FILE]
// Waits (up to 20 s) for a matched reader, publishes `count` RecSample at `rate` (0: as fast as
// possible), writes what it published to the truth CSV (exact round-trip number text), waits for
// acknowledgements and exits 0. Exit 1 if nothing matched.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <charconv>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>

#include "RecTestPubSubTypes.h"
#include "RecTestTypeObject.h"

namespace fdds = eprosima::fastdds::dds;

namespace {

template <class T>
std::string exact(T v) {
  char b[64];
  auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, r.ptr);
}

struct Listener : fdds::DataWriterListener {
  std::atomic<int> matched{0};
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    matched = s.current_count;
  }
};

}  // namespace

int main(int argc, char** argv) {
  int domain = -1;
  long long count = 1000;
  double rate = 1000;
  std::string topic_name = "rectest/Samples", profile_file, writer_profile = "replay.writer", truth;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--domain")
      domain = std::stoi(v);
    else if (k == "--topic")
      topic_name = v;
    else if (k == "--count")
      count = std::stoll(v);
    else if (k == "--rate")
      rate = std::stod(v);
    else if (k == "--profile")
      profile_file = v;
    else if (k == "--writer-profile")
      writer_profile = v;
    else if (k == "--truth")
      truth = v;
    else {
      std::fprintf(stderr, "rec_test_pub: unknown option %s\n", k.c_str());
      return 2;
    }
  }
  if (domain < 0 || profile_file.empty()) {
    std::fprintf(stderr,
                 "usage: rec_test_pub --domain N --profile XML [--topic T] [--count N] [--rate HZ] "
                 "[--truth CSV]\n");
    return 2;
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(profile_file) != ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "rec_test_pub: cannot load %s\n", profile_file.c_str());
    return 2;
  }
  fdds::DomainParticipantQos pqos;
  factory->get_participant_qos_from_profile("recorder.participant", pqos);
  pqos.name("rec_test_pub");
  auto* participant = factory->create_participant(domain, pqos);
  if (!participant) return 3;
  // Registered before the type: register_type() copies the TypeObject into the writer's
  // discovery data, where the recorder finds it.
  registerRecTestTypes();
  fdds::TypeSupport type(new rectest::RecSamplePubSubType());
  type.register_type(participant);
  auto* topic =
      participant->create_topic(topic_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  auto* pub = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  Listener listener;
  auto* writer = pub->create_datawriter_with_profile(topic, writer_profile, &listener);
  if (!topic || !pub || !writer) {
    std::fprintf(stderr, "rec_test_pub: cannot create writer (profile %s)\n",
                 writer_profile.c_str());
    return 3;
  }
  const auto t_wait = std::chrono::steady_clock::now();
  while (listener.matched == 0 &&
         std::chrono::steady_clock::now() - t_wait < std::chrono::seconds(20)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (listener.matched == 0) {
    std::fprintf(stderr, "rec_test_pub: no reader matched on %s\n", topic_name.c_str());
    return 1;
  }
  std::ofstream out;
  if (!truth.empty()) {
    out.open(truth);
    out << "counter,value_m[0],value_m[1],value_m[2],ratio,position_m[0],position_m[1],position_m["
           "2],label,phase,odd\n";
  }
  std::uint64_t lcg = 0x9E3779B97F4A7C15ull;
  auto uniform = [&lcg]() {
    lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(lcg >> 11) * (1.0 / 9007199254740992.0) * 2.0 - 1.0;
  };
  rectest::RecSample s;
  const auto t0 = std::chrono::steady_clock::now();
  long long failed = 0;
  for (long long n = 1; n <= count; ++n) {
    if (rate > 0) {
      std::this_thread::sleep_until(
          t0 + std::chrono::nanoseconds(static_cast<long long>((n - 1) * 1e9 / rate)));
    }
    s.counter(static_cast<unsigned long long>(n));
    s.stamp_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(
                   std::chrono::system_clock::now().time_since_epoch())
                   .count());
    s.value_m({uniform() * 1e3, uniform() * 1e-6, uniform()});
    s.ratio(static_cast<float>(n) / 7.0f);
    s.position_m()[0] = uniform();
    s.position_m()[1] = uniform();
    s.position_m()[2] = 1.0 + uniform() * 1e-3;
    std::vector<int32_t> extra;
    for (long long k = 0; k < n % 4; ++k) extra.push_back(static_cast<int32_t>(n * 10 + k));
    s.extra(extra);
    s.label("s" + std::to_string(n));
    s.phase(n == count ? 2 : 1);
    s.odd(n % 2 == 1);
    if (!writer->write(&s)) ++failed;
    if (out.is_open()) {
      out << n << ',' << exact(s.value_m()[0]) << ',' << exact(s.value_m()[1]) << ','
          << exact(s.value_m()[2]) << ',' << exact(s.ratio()) << ',' << exact(s.position_m()[0])
          << ',' << exact(s.position_m()[1]) << ',' << exact(s.position_m()[2]) << ','
          << s.label().to_string() << ',' << s.phase() << ',' << (n % 2 == 1 ? "true" : "false")
          << '\n';
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0));
  std::printf("rec_test_pub: %lld samples in %.3f s on %s (%lld write failures)\n", count, secs,
              topic_name.c_str(), failed);
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return failed == 0 ? 0 : 4;
}
