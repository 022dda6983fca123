// The recorder's DDS listener side (Fast DDS threads): writer discovery, samples taken and
// queued for the writer thread, lost samples and QoS mismatches as events.
#include "listeners.hpp"

#include <fastrtps/types/TypeObjectFactory.h>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <chrono>
#include <cstring>
#include <thread>

namespace hexapod::recorder {

using telemetry::wallClockNs;
using telemetry::pb::Event;

namespace {
std::string reprText(const std::vector<fdds::DataRepresentationId_t>& r) {
  std::string s;
  for (auto id : r) s += (s.empty() ? "" : ",") + std::to_string(static_cast<int>(id));
  return s.empty() ? "0" : s;
}
}  // namespace

void Recorder::ParticipantListener::on_publisher_discovery(
    fdds::DomainParticipant* p, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) {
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
  if (w.has_type() && w.has_type_id() &&
      w.type().m_type_object._d() == eprosima::fastrtps::types::EK_COMPLETE &&
      w.type_id().m_type_identifier._d() == eprosima::fastrtps::types::EK_COMPLETE) {
    eprosima::fastrtps::types::TypeObjectFactory::get_instance()->add_type_object(
        d.info.type_name(), &w.type_id().m_type_identifier, &w.type().m_type_object);
  }
  r_.onWriterDiscovered(std::move(d));
}

void Recorder::TopicReader::on_data_available(fdds::DataReader* r) { paceReceive(takeAll(r)); }

std::int64_t Recorder::TopicReader::takeAll(fdds::DataReader* r) {
  const std::lock_guard<std::mutex> l(take_mutex);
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
  return newest_source_ns;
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
void Recorder::TopicReader::paceReceive(std::int64_t newest_source_ns) const {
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

}  // namespace hexapod::recorder
