#include "recorder.hpp"

#include <fnmatch.h>
#include <sys/resource.h>
#include <unistd.h>

#include <fastrtps/types/TypeObjectFactory.h>
#include <spdlog/spdlog.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <hexapod/idl/register_types.hpp>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <thread>
#include <tuple>

#include "gettid_cache.hpp"

namespace hexapod::recorder {

using telemetry::wallClockNs;
using telemetry::pb::Event;
using telemetry::pb::Record;

namespace {
std::string reprText(const std::vector<fdds::DataRepresentationId_t>& r) {
  std::string s;
  for (auto id : r) s += (s.empty() ? "" : ",") + std::to_string(static_cast<int>(id));
  return s.empty() ? "0" : s;
}
}  // namespace

bool Recorder::ReaderKey::operator<(const ReaderKey& o) const {
  return std::tie(topic, reliable, transient_local, exclusive, representation, partitions) <
         std::tie(o.topic, o.reliable, o.transient_local, o.exclusive, o.representation,
                  o.partitions);
}

// ---------------------------------------------------------------- DDS listeners

class Recorder::ParticipantListener : public fdds::DomainParticipantListener {
 public:
  explicit ParticipantListener(Recorder& r) : r_(r) {}
  void on_publisher_discovery(fdds::DomainParticipant* p,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    const auto& w = info.info;
    if (w.guid().guidPrefix == p->guid().guidPrefix)
      return;  // (none today: Health is on the Node's participant)
    Discovery d;
    d.info.set_guid(telemetry::guidBytes(w.guid()));
    d.info.set_topic(w.topicName().to_string());
    d.info.set_type_name(w.typeName().to_string());
    d.info.set_reliable(w.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS);
    d.info.set_keyed(w.topicKind() == eprosima::fastrtps::rtps::WITH_KEY);
    d.info.set_discovered_ns(wallClockNs());
    d.info.set_removed(info.status ==
                       eprosima::fastrtps::rtps::WriterDiscoveryInfo::REMOVED_WRITER);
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
    if (w.has_type() && w.has_type_id() &&
        w.type().m_type_object._d() == eprosima::fastrtps::types::EK_COMPLETE &&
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
  if (age > -500'000 && age < 500'000)
    std::this_thread::sleep_for(std::chrono::duration<double>(pause));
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

void Recorder::TopicReader::on_requested_incompatible_qos(
    fdds::DataReader*, const fdds::RequestedIncompatibleQosStatus& s) {
  Event ev;
  ev.set_kind(Event::INCOMPATIBLE_QOS);
  ev.set_time_ns(wallClockNs());
  ev.set_topic(key.topic);
  ev.set_count(static_cast<std::uint64_t>(s.total_count_change));
  ev.set_message("incompatible QoS, policy id " + std::to_string(s.last_policy_id));
  owner->enqueueEvent(std::move(ev));
}

// ---------------------------------------------------------------- construction

Recorder::Recorder(dds::Node& node, const dds::ServiceContext& ctx,
                   const RecorderSettings& settings)
    : s_(settings),
      domain_id_(ctx.node.domain_id),
      participant_profile_(ctx.node.participant_profile) {
  // A file size limit must give EFBIG (a clear error, the segment cut back), not kill the process.
  std::signal(SIGXFSZ, SIG_IGN);
  std::signal(SIGPIPE, SIG_IGN);
  // Types are stored as Fast DDS TypeObjects: those of idl/ (registered here, in the recorder
  // only: see idl/CMakeLists.txt) and those a writer announces in its discovery data.
  hexapod::idl::registerAllTypes();
  if (s_.gettid_cache) {
    std::string why_not;
    const int slots = enableGettidCache(&why_not);
    if (slots > 0)
      spdlog::info("recorder: gettid cache on ({} syscall slot(s) of libfastrtps)", slots);
    else
      spdlog::warn("recorder: gettid cache not active: {}", why_not);
  }
  // Every thread created from here on (the recording participant's, the writer thread, the
  // heartbeat) inherits this thread's nice value. Linux keeps it per thread.
  errno = 0;
  const int current = ::getpriority(PRIO_PROCESS, 0);
  if (errno == 0 && current != s_.nice && ::setpriority(PRIO_PROCESS, 0, s_.nice) != 0) {
    spdlog::warn(
        "recorder: cannot set nice {} ({}): running at nice {}, samples may be lost under load",
        s_.nice, std::strerror(errno), current);
  }

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos pqos;  // the profiles file is loaded: the Node did it
  if (factory->get_participant_qos_from_profile(participant_profile_, pqos) !=
      ReturnCode_t::RETCODE_OK)
    throw dds::DdsError("participant profile '" + participant_profile_ + "' not found in " +
                        ctx.node.profile_file);
  pqos.name(ctx.name + "-data");
  pb_header_.set_domain_id(static_cast<std::uint32_t>(domain_id_));
  char host[256] = {0};
  ::gethostname(host, sizeof host - 1);
  pb_header_.set_host(host);
  plistener_ = std::make_unique<ParticipantListener>(*this);
  // Fast DDS creates the participant's receive and event threads in create_participant; they
  // inherit the creating thread's policy. A thread of its own raises the priority, so that only
  // they run SCHED_FIFO (not this thread, the writer thread or the heartbeat).
  std::thread([&] {
    if (s_.realtime_priority > 0 && !dds::PeriodicClock::tryRealtimePriority(s_.realtime_priority))
      spdlog::warn(
          "recorder: cannot set SCHED_FIFO priority {} (no CAP_SYS_NICE?): its receive threads run "
          "at "
          "normal priority, samples may be lost under load",
          s_.realtime_priority);
    participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(domain_id_), pqos,
                                               plistener_.get(), fdds::StatusMask::none());
  }).join();
  if (participant_ == nullptr)
    throw dds::DdsError("cannot create the recording participant on domain " +
                        std::to_string(domain_id_));
  try {
    fdds::DataReaderQos check;
    auto* sub = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (sub == nullptr) throw dds::DdsError("cannot create DDS subscriber");
    if (sub->get_datareader_qos_from_profile(s_.reader_profile, check) != ReturnCode_t::RETCODE_OK)
      throw dds::DdsError("reader profile '" + s_.reader_profile + "' not found in " +
                          ctx.node.profile_file);
    subscribers_[""] = sub;
    health_ = std::make_unique<dds::ServiceHealth>(node, ctx.name, ctx.heartbeat_hz);
  } catch (...) {
    // No destructor runs after a throwing constructor: the participant (whose listener is about
    // to go) must not outlive this.
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw;
  }
  files_ = std::make_unique<telemetry::SegmentWriter>(s_.files, pb_header_);
  if (!files_->ok()) {
    spdlog::error("recorder: {}", files_->lastError());
    setState(msg::STATE_FAULT, kErrorDisk, files_->lastError());
  } else {
    spdlog::info("recorder: recording to {}", files_->currentFile());
    setState(msg::STATE_ENABLED, 0, "recording to " + s_.files.directory);
  }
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
  if (participant_ != nullptr) {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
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
  health_->cycle();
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
    auto* raw =
        new telemetry::RawPubSubType(type_name, d.info.keyed(), d.max_size ? d.max_size : 1024);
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
    if (sub == nullptr)
      throw std::runtime_error("cannot create subscriber for partitions " + d.key.partitions);
  }
  fdds::DataReaderQos q;
  sub->get_datareader_qos_from_profile(s_.reader_profile, q);
  q.reliability().kind =
      d.key.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind =
      d.key.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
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

void Recorder::setState(msg::LifecycleState state, std::uint32_t code, const std::string& text) {
  if (state == msg::STATE_FAULT && health_->state() != msg::STATE_FAULT)
    spdlog::error("recorder: FAULT (code {}): {}", code, text);
  health_->set(state, code, text);
}

void Recorder::stop() {
  {
    std::lock_guard<std::mutex> l(run_mutex_);
    stop_ = true;
  }
  run_cv_.notify_all();
}

int Recorder::run() {
  const auto t0 = std::chrono::steady_clock::now();
  while (true) {
    {
      std::unique_lock<std::mutex> l(run_mutex_);
      run_cv_.wait_for(l, std::chrono::milliseconds(20), [&] { return stop_.load(); });
    }
    if (stop_) break;
    if (s_.max_seconds > 0 &&
        std::chrono::steady_clock::now() - t0 >= std::chrono::duration<double>(s_.max_seconds))
      break;
    handleDiscoveries();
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
  setState(msg::STATE_STOPPING, 0, "stopped");
  const RecorderSummary s = summary();
  spdlog::info(
      "recorder: {} samples from {} writers in {} segments; gaps {} ({} samples missing), "
      "DDS lost {}, dropped {}{}",
      s.samples, s.writers, s.segments, s.gaps, s.missing, s.dds_lost, s.dropped,
      s.error.empty() ? "" : "; last error: " + s.error);
  const int rc = s.error.empty() ? 0 : 1;
  // The recording is complete and closed here; what is left is deleting the DDS entities (this
  // object's, then the Node's), which was seen to lock up once under heavy load (above): do not
  // hang on it.
  std::thread([rc] {
    std::this_thread::sleep_for(std::chrono::seconds(10));
    std::fprintf(
        stderr,
        "recorder: Fast DDS did not shut down within 10 s; exiting (the recording is complete)\n");
    std::fflush(stderr);
    std::_Exit(rc);
  }).detach();
  return rc;
}

RecorderSummary Recorder::summary() const {
  std::lock_guard<std::mutex> l(status_mutex_);
  return summary_;
}

}  // namespace hexapod::recorder
