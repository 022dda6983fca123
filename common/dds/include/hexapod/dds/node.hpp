#pragma once
// A DDS participant with its publisher, subscriber and topics, plus typed writer/reader
// helpers. QoS comes only from XML profiles (deploy/qos/*.xml), picked by name.
// Fast DDS-examples style: every entity is checked at creation and a failure throws DdsError.
#include "hexapod/dds/cpu.hpp"
#include "hexapod/dds/peer_identity.hpp"
#include "hexapod/dds/topics.hpp"
#include "hexapod/security/security.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace hexapod::dds {

namespace fdds = eprosima::fastdds::dds;

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Where a participant comes from. Nothing here has a default that matters: the domain id and
/// the profile file come from the service config or the command line.
struct NodeOptions {
  NodeOptions() = default;
  NodeOptions(int domain, std::string profile, std::string participant, std::string node_name,
              int priority = 0, std::vector<int> cpu_list = {}, bool poll = false)
      : domain_id(domain),
        profile_file(std::move(profile)),
        participant_profile(std::move(participant)),
        name(std::move(node_name)),
        realtime_priority(priority),
        cpus(std::move(cpu_list)),
        idle_poll(poll) {}
  int domain_id = -1;        ///< 0..232
  std::string profile_file;  ///< Fast DDS XML profiles file (absolute path)
  std::string participant_profile = "hexapod.participant";
  std::string name;  ///< participant name (the service name)
  /// SCHED_FIFO priority set on the calling thread before the participant exists (so Fast
  /// DDS's threads inherit it); 0: leave the scheduling alone.
  int realtime_priority = 0;
  /// CPUs for the calling thread, set before the participant exists (Fast DDS's threads inherit
  /// them); empty: any. Refused (a CPU not on this machine): a warning, any CPU.
  std::vector<int> cpus;
  /// One SCHED_IDLE spinning thread per CPU of `cpus` for the Node's lifetime (see
  /// ServiceCommon.idle_poll).
  bool idle_poll = false;
  /// DDS-Security: this participant's identity files (tools/hexapod-pki layout or filled by
  /// hand). Set: the files are checked first (hexapod::security::checkIdentity; a bad key,
  /// certificate or signed document throws DdsError naming the file), then the builtin plugins'
  /// properties are added to the participant profile's QoS. Unset: plain DDS (no
  /// authentication, no access control: development only; the services warn).
  std::optional<security::IdentityFiles> security;
};

/// Loads an XML profiles file into the participant factory. Throws DdsError when the file is
/// missing or malformed (Fast DDS would only log and fall back to defaults).
void loadProfiles(const std::string& file);

/// Adds the DDS-Security properties of `options.security` to a participant's QoS, after
/// hexapod::security::checkIdentity (a bad file throws DdsError naming it); nothing on plain
/// DDS. Returns the certificate subject (empty on plain DDS). What Node does, for a process
/// that creates a second participant of its own (the recorder's data participant).
std::string addSecurity(fdds::DomainParticipantQos& qos, const NodeOptions& options);

/// Wall clock (CLOCK_REALTIME), ns since the Unix epoch: the clock of every header timestamp.
std::uint64_t wallNs() noexcept;

template <class T>
class Writer {
 public:
  Writer(fdds::Publisher* pub, fdds::Topic* topic, const std::string& profile);
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  /// Stamps header().publish_time_ns (types that have a header) and writes.
  bool write(T& sample);
  int matched() const { return listener_.matched.load(); }

 private:
  struct Listener : fdds::DataWriterListener {
    std::atomic<int> matched{0};
    void on_publication_matched(fdds::DataWriter*,
                                const fdds::PublicationMatchedStatus& s) override {
      matched = s.current_count;
    }
  };
  fdds::Publisher* pub_;
  fdds::DataWriter* writer_ = nullptr;
  Listener listener_;
};

/// A listener-based reader: the callback runs on a Fast DDS thread and must only hand the
/// sample over (Mailbox, queue). Listeners deliver ~20 us sooner than a WaitSet
/// (docs/benchmarks.md, "Fast DDS on this VM").
template <class T>
class Reader : public fdds::DataReaderListener {
 public:
  using Callback = std::function<void(const T&, const fdds::SampleInfo&)>;
  Reader(fdds::Subscriber* sub, fdds::Topic* topic, const std::string& profile, Callback cb);
  ~Reader() override;
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  int matched() const { return matched_.load(); }
  std::uint64_t deadlineMissed() const { return deadline_missed_.load(); }
  std::uint64_t samplesLost() const { return lost_.load(); }

  void on_data_available(fdds::DataReader* r) override;
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& s) override {
    matched_ = s.current_count;
  }
  void on_requested_deadline_missed(fdds::DataReader*,
                                    const fdds::RequestedDeadlineMissedStatus&) override {
    ++deadline_missed_;
  }
  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus&) override { ++lost_; }

 private:
  fdds::Subscriber* sub_;
  fdds::DataReader* reader_ = nullptr;
  Callback cb_;
  T sample_;
  std::atomic<int> matched_{0};
  std::atomic<std::uint64_t> deadline_missed_{0}, lost_{0};
};

class Node {
 public:
  /// Loads the profile file (throws DdsError on failure) and creates the participant from
  /// `participant_profile` on `domain_id`.
  explicit Node(const NodeOptions& options);
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  /// Writer on `topic_name` with profile "<qos_kind>.writer".
  template <class T>
  std::unique_ptr<Writer<T>> writer(const std::string& topic_name, const std::string& qos_kind) {
    return std::make_unique<Writer<T>>(publisher_, topic<T>(topic_name), qos_kind + ".writer");
  }
  /// Reader on `topic_name` with profile "<qos_kind>.reader".
  template <class T>
  std::unique_ptr<Reader<T>> reader(const std::string& topic_name, const std::string& qos_kind,
                                    typename Reader<T>::Callback cb) {
    return std::make_unique<Reader<T>>(subscriber_, topic<T>(topic_name), qos_kind + ".reader",
                                       std::move(cb));
  }
  const NodeOptions& options() const { return options_; }
  fdds::DomainParticipant* participant() { return participant_; }
  /// True when the participant runs DDS-Security (NodeOptions::security).
  bool secure() const { return peers_ != nullptr; }
  /// This participant's certificate subject ("CN=controller,O=hexapod"); empty on plain DDS.
  const std::string& subject() const { return subject_; }
  /// The authenticated certificate subject of the participant that owns `writer` (a
  /// SampleInfo's sample_identity.writer_guid()), learnt from discovery since the participant
  /// was created; empty on plain DDS or when unknown.
  std::string peerSubject(const eprosima::fastrtps::rtps::GUID_t& writer) const {
    return peers_ ? peers_->subjectOf(writer) : std::string();
  }

 private:
  template <class T>
  fdds::Topic* topic(const std::string& name) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = topics_.find(name);
    if (it != topics_.end()) return it->second;
    fdds::TypeSupport ts(new typename TypeSupportOf<T>::type());
    const std::string& type_name = ts.get_type_name();
    if (ts.register_type(participant_) != ReturnCode_t::RETCODE_OK &&
        participant_->find_type(type_name).empty())
      throw DdsError("cannot register type " + type_name);
    fdds::Topic* t = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
    if (!t) throw DdsError("cannot create topic " + name);
    topics_[name] = t;
    return t;
  }

  NodeOptions options_;
  std::unique_ptr<IdlePoller> idle_poller_;
  std::unique_ptr<PeerIdentities> peers_;  // the participant's listener: outlives it
  std::string subject_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, fdds::Topic*> topics_;
};

// ---- template implementations ----

template <class T>
Writer<T>::Writer(fdds::Publisher* pub, fdds::Topic* topic, const std::string& profile)
    : pub_(pub) {
  writer_ = pub_->create_datawriter_with_profile(topic, profile, &listener_);
  if (!writer_)
    throw DdsError("cannot create writer on " + topic->get_name() + " with profile '" + profile +
                   "' (missing from the XML file?)");
}

template <class T>
Writer<T>::~Writer() {
  if (writer_) {
    writer_->set_listener(nullptr);
    pub_->delete_datawriter(writer_);
  }
}

template <class T>
bool Writer<T>::write(T& sample) {
  if constexpr (requires { sample.header().publish_time_ns(); }) {
    sample.header().publish_time_ns(wallNs());
  } else if constexpr (requires { sample.publish_time_ns(); }) {
    sample.publish_time_ns(wallNs());
  }
  return writer_->write(&sample);
}

template <class T>
Reader<T>::Reader(fdds::Subscriber* sub, fdds::Topic* topic, const std::string& profile,
                  Callback cb)
    : sub_(sub), cb_(std::move(cb)) {
  reader_ = sub_->create_datareader_with_profile(topic, profile, this);
  if (!reader_)
    throw DdsError("cannot create reader on " + topic->get_name() + " with profile '" + profile +
                   "' (missing from the XML file?)");
}

template <class T>
Reader<T>::~Reader() {
  if (reader_) {
    reader_->set_listener(nullptr);
    sub_->delete_datareader(reader_);
  }
}

template <class T>
void Reader<T>::on_data_available(fdds::DataReader* r) {
  fdds::SampleInfo info;
  while (r->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) cb_(sample_, info);
  }
}

}  // namespace hexapod::dds
