// The recorder's main-thread side of discovery: which topics are wanted, and one reader per
// topic and QoS combination, created as writers are discovered.
#include "recorder.hpp"

#include <fnmatch.h>

#include <spdlog/spdlog.h>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <stdexcept>
#include <tuple>

namespace hexapod::recorder {

using telemetry::wallClockNs;
using telemetry::pb::Event;

bool Recorder::ReaderKey::operator<(const ReaderKey& o) const {
  return std::tie(topic, reliable, transient_local, exclusive, representation, partitions) <
         std::tie(o.topic, o.reliable, o.transient_local, o.exclusive, o.representation,
                  o.partitions);
}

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

}  // namespace hexapod::recorder
