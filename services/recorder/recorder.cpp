#include "recorder.hpp"

#include <pthread.h>
#include <sched.h>

#include <fnmatch.h>
#include <unistd.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastrtps/types/TypeObjectFactory.h>
#include <hexapod/idl/register_types.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstring>
#include <thread>
#include <tuple>
#include <stdexcept>

#ifdef HEXAPOD_RECORDER_HEALTH
#include <hexapod/idl/HealthPubSubTypes.h>
#endif

namespace hexapod::recorder {


namespace {
// SCHED_FIFO `priority` for the calling thread while it lives (0: no change); back to normal
// scheduling (the nice value is kept) when it ends.
class RealtimeScope {
 public:
  explicit RealtimeScope(int priority) {
    if (priority <= 0) return;
    sched_param sp{};
    sp.sched_priority = priority;
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0) {
      active_ = true;
    } else {
      spdlog::warn("recorder: cannot set SCHED_FIFO priority {} (no CAP_SYS_NICE?): its receive threads run at "
                   "normal priority, samples may be lost under load", priority);
    }
  }
  ~RealtimeScope() {
    if (!active_) return;
    sched_param sp{};
    pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp);
  }
  RealtimeScope(const RealtimeScope&) = delete;
  RealtimeScope& operator=(const RealtimeScope&) = delete;

 private:
  bool active_ = false;
};
}  // namespace

using telemetry::pb::Event;
using telemetry::pb::Record;
using telemetry::wallClockNs;

namespace {
enum InternalState { kStarting = 0, kRecording = 1, kFault = 2, kStopping = 3 };

std::string reprText(const std::vector<fdds::DataRepresentationId_t>& r) {
  std::string s;
  for (auto id : r) s += (s.empty() ? "" : ",") + std::to_string(static_cast<int>(id));
  return s.empty() ? "0" : s;
}
}  // namespace

bool Recorder::ReaderKey::operator<(const ReaderKey& o) const {
  return std::tie(topic, reliable, transient_local, exclusive, representation, partitions) <
         std::tie(o.topic, o.reliable, o.transient_local, o.exclusive, o.representation, o.partitions);
}

// ---------------------------------------------------------------- DDS listeners

class Recorder::ParticipantListener : public fdds::DomainParticipantListener {
 public:
  explicit ParticipantListener(Recorder& r) : r_(r) {}
  void on_publisher_discovery(fdds::DomainParticipant* p,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    const auto& w = info.info;
    if (w.guid().guidPrefix == p->guid().guidPrefix) return;  // (none today: Health has its own participant)
    Discovery d;
    d.info.set_guid(telemetry::guidBytes(w.guid()));
    d.info.set_topic(w.topicName().to_string());
    d.info.set_type_name(w.typeName().to_string());
    d.info.set_reliable(w.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS);
    d.info.set_keyed(w.topicKind() == eprosima::fastrtps::rtps::WITH_KEY);
    d.info.set_discovered_ns(wallClockNs());
    d.info.set_removed(info.status == eprosima::fastrtps::rtps::WriterDiscoveryInfo::REMOVED_WRITER);
    d.max_size = w.typeMaxSerialized();
    d.representation = w.m_qos.representation.m_value;
    d.key.topic = d.info.topic();
    d.key.reliable = d.info.reliable();
    d.key.transient_local = w.m_qos.m_durability.kind != fdds::VOLATILE_DURABILITY_QOS;
    d.key.exclusive = w.m_qos.m_ownership.kind == fdds::EXCLUSIVE_OWNERSHIP_QOS;
    d.key.representation = reprText(d.representation);
    for (const auto& name : w.m_qos.m_partition.names()) d.key.partitions += name + ";";
    if (info.status == eprosima::fastrtps::rtps::WriterDiscoveryInfo::CHANGED_QOS_WRITER) return;
    // A writer whose process registered its TypeObjects announces its type's complete object
    // (not the types it refers to); known here, describeType() can store it.
    if (w.has_type() && w.has_type_id() && w.type().m_type_object._d() == eprosima::fastrtps::types::EK_COMPLETE &&
        w.type_id().m_type_identifier._d() == eprosima::fastrtps::types::EK_COMPLETE) {
      eprosima::fastrtps::types::TypeObjectFactory::get_instance()->add_type_object(
          d.info.type_name(), &w.type_id().m_type_identifier, &w.type().m_type_object);
    }
    r_.onWriterDiscovered(std::move(d));
  }

 private:
  Recorder& r_;
};

void Recorder::TopicReader::on_data_available(fdds::DataReader* r) {
  fdds::SampleInfo info;
  std::int64_t newest_source_ns = 0;
  // sample.bytes keeps its capacity from one call to the next: no allocation per sample.
  while (r->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    Item it;
    it.reader = this;
    const auto& g = info.sample_identity.writer_guid();
    std::memcpy(it.guid.data(), g.guidPrefix.value, 12);
    std::memcpy(it.guid.data() + 12, g.entityId.value, 4);
    it.seq = static_cast<std::uint64_t>(info.sample_identity.sequence_number().to64long());
    it.source_ns = telemetry::toNs(info.source_timestamp);
    it.reception_ns = telemetry::toNs(info.reception_timestamp);
    it.size = sample.bytes.size();
    owner->enqueue(it, sample.bytes.data());
    newest_source_ns = it.source_ns;
  }
  paceReceive(newest_source_ns);
}

// On the receive thread, after each batch of samples taken. If the newest one is fresh (its
// source time within 0.5 ms of now) the thread has caught up with the writers: it pauses
// receive_batch_s, the socket gathers the next samples, and it reads them back to back. So the
// thread wakes about once per pause instead of once per sample (9 000 samples/s at 1 kHz; a
// wake costs tens of microseconds of CPU on a paravirtualised VM). A backlog (older samples,
// e.g. after the loop preempted this thread) is read without pauses, so the pause never limits
// the record rate. Freshness is judged on the writer's clock: a writer host whose clock is off
// by more than 0.5 ms makes every sample look old (or from the future): no pauses, only more
// wakes. The socket buffer (8 MiB) holds ~0.4 s of the loop's samples.
void Recorder::TopicReader::paceReceive(std::int64_t newest_source_ns) {
  const double pause = owner->s_.receive_batch_s;
  if (pause <= 0 || newest_source_ns <= 0) return;
  const std::int64_t age = wallClockNs() - newest_source_ns;
  if (age > -500'000 && age < 500'000) std::this_thread::sleep_for(std::chrono::duration<double>(pause));
}

void Recorder::TopicReader::on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) {
  owner->dds_lost_ += static_cast<std::uint64_t>(s.total_count_change);
  Event ev;
  ev.set_kind(Event::SAMPLE_LOST);
  ev.set_time_ns(wallClockNs());
  ev.set_topic(key.topic);
  ev.set_count(static_cast<std::uint64_t>(s.total_count_change));
  ev.set_message("DDS sample lost (total " + std::to_string(s.total_count) + ")");
  owner->enqueueEvent(std::move(ev));
}

void Recorder::TopicReader::on_requested_incompatible_qos(fdds::DataReader*,
                                                       const fdds::RequestedIncompatibleQosStatus& s) {
  Event ev;
  ev.set_kind(Event::INCOMPATIBLE_QOS);
  ev.set_time_ns(wallClockNs());
  ev.set_topic(key.topic);
  ev.set_count(static_cast<std::uint64_t>(s.total_count_change));
  ev.set_message("incompatible QoS, policy id " + std::to_string(s.last_policy_id));
  owner->enqueueEvent(std::move(ev));
}


// ---------------------------------------------------------------- construction

Recorder::Recorder(RecorderSettings settings) : s_(std::move(settings)) {
  // Types are stored as Fast DDS TypeObjects: those of idl/ (registered here, in the recorder
  // only: see idl/CMakeLists.txt) and those a writer announces in its discovery data.
  hexapod::idl::registerAllTypes();
  if (!s_.idl_paths.empty()) {
    spdlog::warn("recorder: idl_paths / --idl are no longer used: types are stored as Fast DDS TypeObjects");
  }

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  for (const auto& f : s_.profile_files) {
    if (factory->load_XML_profiles_file(f) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot load Fast DDS XML profiles file " + f +
                               " (missing, malformed or not valid for Fast DDS 2.9)");
    }
  }
  fdds::DomainParticipantQos pqos;
  if (factory->get_participant_qos_from_profile(s_.participant_profile, pqos) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("participant profile '" + s_.participant_profile + "' not found in the XML files");
  }
  pb_header_.set_domain_id(static_cast<std::uint32_t>(s_.domain_id));
  char host[256] = {0};
  ::gethostname(host, sizeof host - 1);
  pb_header_.set_host(host);
  files_ = std::make_unique<telemetry::SegmentWriter>(s_.files, pb_header_);
  if (!files_->ok()) {
    spdlog::error("recorder: {}", files_->lastError());
    setState(kFault, kErrorDisk, files_->lastError());
  } else {
    spdlog::info("recorder: recording to {}", files_->currentFile());
    setState(kRecording, 0, "recording to " + s_.files.directory);
  }

  plistener_ = std::make_unique<ParticipantListener>(*this);
  {
    // Fast DDS creates the participant's receive and event threads here; they inherit this
    // thread's policy, so only they run SCHED_FIFO (the writer thread, created below, does not).
    RealtimeScope rt(s_.realtime_priority);
    participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(s_.domain_id), pqos,
                                               plistener_.get(), fdds::StatusMask::none());
  }
  if (participant_ == nullptr) {
    throw std::runtime_error("cannot create DDS participant on domain " + std::to_string(s_.domain_id));
  }
  fdds::DataReaderQos check;
  auto* sub = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (sub == nullptr) throw std::runtime_error("cannot create DDS subscriber");
  if (sub->get_datareader_qos_from_profile(s_.reader_profile, check) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("reader profile '" + s_.reader_profile + "' not found in the XML files");
  }
  subscribers_[""] = sub;

#ifdef HEXAPOD_RECORDER_HEALTH
  // Health goes out from a participant of its own: the recording participant registers the
  // opaque type under every discovered type name, Health's included (a participant holds one
  // type per name). The recorder thus records its own heartbeat too.
  pqos.name("recorder-health");
  health_participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(s_.domain_id), pqos);
  if (health_participant_ == nullptr) throw std::runtime_error("cannot create the Health participant");
  publisher_ = health_participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  if (publisher_ == nullptr) throw std::runtime_error("cannot create DDS publisher");
  fdds::TypeSupport health_type(new hexapod::msg::HealthPubSubType());
  health_type.register_type(health_participant_);
  health_topic_ = health_participant_->create_topic(s_.health_topic, health_type.get_type_name(),
                                                    fdds::TOPIC_QOS_DEFAULT);
  if (health_topic_ == nullptr) throw std::runtime_error("cannot create topic " + s_.health_topic);
  health_writer_ = publisher_->create_datawriter_with_profile(health_topic_, s_.health_writer_profile);
  if (health_writer_ == nullptr) {
    throw std::runtime_error("cannot create Health writer with profile '" + s_.health_writer_profile + "'");
  }
#else
  spdlog::warn("recorder: built without the project's IDL: no Health topic, status is logged only");
#endif
  writer_thread_ = std::thread([this] { writerLoop(); });
}

Recorder::~Recorder() {
  stop();
  for (auto& [key, r] : readers_) {
    if (r->reader) {
      r->reader->set_listener(nullptr);
      r->subscriber->delete_datareader(r->reader);
      r->reader = nullptr;
    }
  }
  writer_stop_ = true;
  q_cv_.notify_all();
  if (writer_thread_.joinable()) writer_thread_.join();
  for (auto* p : {participant_, health_participant_}) {
    if (p != nullptr) {
      p->delete_contained_entities();
      fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
    }
  }
}

// ---------------------------------------------------------------- listener side

void Recorder::onWriterDiscovered(Discovery d) {
  std::lock_guard<std::mutex> l(disc_mutex_);
  if (!d.info.removed()) writer_keys_[d.info.guid()] = d.key;
  discoveries_.push_back(std::move(d));
}

void Recorder::enqueue(const Item& item, const std::uint8_t* payload) {
  std::size_t n;
  {
    std::lock_guard<std::mutex> l(q_mutex_);
    if (queue_.items.size() >= s_.queue_max_samples) {
      ++queue_dropped_;
      return;
    }
    queue_.items.push_back(item);
    queue_.items.back().offset = queue_.bytes.size();
    queue_.bytes.insert(queue_.bytes.end(), payload, payload + item.size);
    n = queue_.items.size();
  }
  samples_in_.fetch_add(1, std::memory_order_relaxed);
  if (n == 8192) q_cv_.notify_one();  // the writer thread wakes on its own every few ms
}

void Recorder::enqueueEvent(Event ev) {
  Item it;
  std::lock_guard<std::mutex> l(q_mutex_);
  it.offset = queue_.events.size();
  queue_.events.push_back(std::move(ev));
  queue_.items.push_back(it);
}

// ---------------------------------------------------------------- main thread

bool Recorder::topicWanted(const std::string& topic) const {
  for (const auto& p : s_.exclude_topics) {
    if (::fnmatch(p.c_str(), topic.c_str(), 0) == 0) return false;
  }
  if (s_.include_topics.empty()) return true;
  for (const auto& p : s_.include_topics) {
    if (::fnmatch(p.c_str(), topic.c_str(), 0) == 0) return true;
  }
  return false;
}

void Recorder::handleDiscoveries() {
  std::deque<Discovery> todo;
  {
    std::lock_guard<std::mutex> l(disc_mutex_);
    todo.swap(discoveries_);
  }
  for (auto& d : todo) {
    const std::string gtext = telemetry::guidToString(d.info.guid());
    Event ev;
    ev.set_time_ns(wallClockNs());
    ev.set_topic(d.info.topic());
    ev.set_writer_guid(d.info.guid());
    *ev.mutable_writer() = d.info;
    if (d.info.removed()) {
      ev.set_kind(Event::WRITER_REMOVED);
      spdlog::info("recorder: writer {} on {} left", gtext, d.info.topic());
      enqueueEvent(std::move(ev));
      continue;
    }
    if (!topicWanted(d.info.topic())) {
      spdlog::info("recorder: not recording {} (topic filter)", d.info.topic());
      continue;
    }
    spdlog::info("recorder: writer {} on {} ({}, {})", gtext, d.info.topic(), d.info.type_name(),
                 d.info.reliable() ? "reliable" : "best effort");
    // The event (and with it the type's IDL) goes into the queue before the reader exists, so
    // it precedes the writer's first sample in the file.
    ev.set_kind(Event::WRITER_DISCOVERED);
    enqueueEvent(ev);
    try {
      createReader(d);
    } catch (const std::exception& e) {
      Event err = ev;
      err.set_kind(Event::ERROR);
      err.set_message(std::string("cannot record this writer: ") + e.what());
      spdlog::error("recorder: cannot record {}: {}", d.info.topic(), e.what());
      enqueueEvent(std::move(err));
    }
  }
}

void Recorder::createReader(const Discovery& d) {
  if (readers_.count(d.key)) return;  // an existing reader matches this writer too
  const std::string& type_name = d.info.type_name();
  auto tt = types_.find(type_name);
  if (tt == types_.end() && !participant_->find_type(type_name).empty()) {
    throw std::runtime_error("type name " + type_name + " is already registered with another type");
  }
  if (tt == types_.end()) {
    auto* raw = new telemetry::RawPubSubType(type_name, d.info.keyed(), d.max_size ? d.max_size : 1024);
    fdds::TypeSupport ts(raw);
    if (ts.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot register type " + type_name);
    }
    tt = types_.emplace(type_name, nullptr).first;
  }
  auto topic_it = topics_.find(d.key.topic);
  if (topic_it == topics_.end()) {
    fdds::Topic* t = participant_->create_topic(d.key.topic, type_name, fdds::TOPIC_QOS_DEFAULT);
    if (t == nullptr) throw std::runtime_error("cannot create topic " + d.key.topic);
    topic_it = topics_.emplace(d.key.topic, t).first;
  } else if (topic_it->second->get_type_name() != type_name) {
    throw std::runtime_error("topic " + d.key.topic + " already recorded with type " +
                             topic_it->second->get_type_name() + ", writer uses " + type_name);
  }
  fdds::Subscriber*& sub = subscribers_[d.key.partitions];
  if (sub == nullptr) {
    fdds::SubscriberQos sq = fdds::SUBSCRIBER_QOS_DEFAULT;
    std::string p = d.key.partitions;
    for (std::size_t pos; (pos = p.find(';')) != std::string::npos; p.erase(0, pos + 1)) {
      sq.partition().push_back(p.substr(0, pos).c_str());
    }
    sub = participant_->create_subscriber(sq);
    if (sub == nullptr) throw std::runtime_error("cannot create subscriber for partitions " + d.key.partitions);
  }
  fdds::DataReaderQos q;
  sub->get_datareader_qos_from_profile(s_.reader_profile, q);
  q.reliability().kind = d.key.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = d.key.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  q.ownership().kind = d.key.exclusive ? fdds::EXCLUSIVE_OWNERSHIP_QOS : fdds::SHARED_OWNERSHIP_QOS;
  if (!d.representation.empty()) q.type_consistency().representation.m_value = d.representation;

  auto tr = std::make_unique<TopicReader>();
  tr->owner = this;
  tr->key = d.key;
  tr->type_name = type_name;
  tr->subscriber = sub;
  for (auto& [k, other] : readers_) {
    if (k.topic == d.key.topic) {
      other->shared_topic = true;
      tr->shared_topic = true;
    }
  }
  tr->reader = sub->create_datareader(topic_it->second, q, tr.get(), fdds::StatusMask::all());
  if (tr->reader == nullptr) throw std::runtime_error("cannot create reader on " + d.key.topic);
  readers_.emplace(d.key, std::move(tr));
}

void Recorder::setState(int state, std::uint32_t code, const std::string& text) {
  std::lock_guard<std::mutex> l(status_mutex_);
  if (state != state_ || code != error_code_ || text != status_text_) status_changed_ = true;
  state_ = state;
  error_code_ = code;
  status_text_ = text;
}

void Recorder::publishHealth(bool force) {
  const std::int64_t now = wallClockNs();
  std::unique_lock<std::mutex> l(status_mutex_);
  const bool due = now - last_health_ns_ >= static_cast<std::int64_t>(1e9 / s_.heartbeat_hz);
  if (!force && !due && !status_changed_) return;
  const bool changed = status_changed_;
  status_changed_ = false;
  const std::uint64_t samples = samples_in_.load();
  const double dt = last_health_ns_ ? (now - last_health_ns_) * 1e-9 : 0.0;
  const double rate = dt > 0 ? (samples - last_health_samples_) / dt : 0.0;
  last_health_ns_ = now;
  last_health_samples_ = samples;
  ++health_counter_;
  const std::string text = status_text_;
  if (changed) {
    if (state_ == kFault) spdlog::error("recorder: FAULT (code {}): {}", error_code_, text);
    else spdlog::info("recorder: state {}: {}", state_, text);
  }
#ifdef HEXAPOD_RECORDER_HEALTH
  hexapod::msg::Health h;
  h.service("recorder");
  switch (state_) {
    case kStarting: h.state(hexapod::msg::STATE_STARTING); break;
    case kRecording: h.state(hexapod::msg::STATE_ENABLED); break;
    case kFault: h.state(hexapod::msg::STATE_FAULT); break;
    default: h.state(hexapod::msg::STATE_STOPPING); break;
  }
  h.error_code(error_code_);
  h.text(text.substr(0, 159).c_str());
  h.publish_time_ns(static_cast<unsigned long long>(now));
  h.counter(health_counter_);
  h.cycles(samples);
  h.overruns(summary_.dropped + summary_.missing);
  h.loop_rate_hz(rate);
  l.unlock();
  health_writer_->write(&h);
#else
  (void)rate;
#endif
}

void Recorder::stop() {
  {
    std::lock_guard<std::mutex> l(run_mutex_);
    stop_ = true;
  }
  run_cv_.notify_all();
}

void Recorder::run(double max_seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  publishHealth(true);
  while (true) {
    {
      std::unique_lock<std::mutex> l(run_mutex_);
      run_cv_.wait_for(l, std::chrono::milliseconds(20), [&] { return stop_.load(); });
    }
    if (stop_) break;
    if (max_seconds > 0 && std::chrono::steady_clock::now() - t0 >= std::chrono::duration<double>(max_seconds)) break;
    handleDiscoveries();
    publishHealth(false);
  }
  handleDiscoveries();
  // No new samples after this; then the writer thread drains the queue and closes the segment.
  // The readers are deleted later (destructor): Fast DDS 2.9.1 was seen to lock up for good in
  // delete_datareader while writers left (its event thread and a receive thread waiting for
  // each other's mutex), and the recording must be complete and closed before that can happen.
  for (auto& [key, r] : readers_) {
    if (r->reader) r->reader->set_listener(nullptr);
  }
  writer_stop_ = true;
  q_cv_.notify_all();
  if (writer_thread_.joinable()) writer_thread_.join();
  setState(kStopping, 0, "stopped");
  publishHealth(true);
  const RecorderSummary s = summary();
  spdlog::info("recorder: {} samples from {} writers in {} segments; gaps {} ({} samples missing), "
               "DDS lost {}, dropped {}{}", s.samples, s.writers, s.segments, s.gaps, s.missing,
               s.dds_lost, s.dropped, s.error.empty() ? "" : "; last error: " + s.error);
}

RecorderSummary Recorder::summary() const {
  std::lock_guard<std::mutex> l(status_mutex_);
  return summary_;
}

}  // namespace hexapod::recorder
