#pragma once
// Recorder service: records every topic of the DDS domain to framed Protobuf segments
// (common/telemetry). See README.md. Started by dds::runService (main.cpp) like every service.
//
// Readers:  one per discovered (topic, reliability, durability, ownership, representation)
//           combination, created at run time from DDS discovery (DomainParticipantListener::
//           on_publisher_discovery) on the recording participant (its own, see below) with the
//           opaque RawPubSubType registered under the writer's type name; QoS profile
//           `reader_profile` (RELIABLE, KEEP_ALL) with the writer's reliability/durability/
//           ownership/representation mirrored so every writer matches.
// Writers:  Health (dds::ServiceHealth on the service's Node: heartbeat_hz and on every state
//           change). The Node's participant is not the recording one: that one registers the
//           opaque type under every discovered type name, Health's included (a participant
//           holds one type per name); so the recorder records its own heartbeat too.
// Params:   RecorderSettings (recorder_config.hpp) + the common block (ServiceContext).
// Threads:  DDS listener threads only copy the sample into the queue; the writer thread owns
//           the SegmentWriter (disk I/O, gap tracking, rotation, flush, error recovery); the
//           caller's thread runs run(): creates readers for discovered writers.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "hexapod/dds/service.hpp"
#include "hexapod/telemetry/gaps.hpp"
#include "hexapod/telemetry/raw_type.hpp"
#include "hexapod/telemetry/type_decoder.hpp"
#include "hexapod/telemetry/writer.hpp"
#include "recorder_config.hpp"
#include "recording.pb.h"

namespace hexapod::recorder {

namespace fdds = eprosima::fastdds::dds;

// Totals, for the log summary and tests.
struct RecorderSummary {
  std::uint64_t samples = 0, writers = 0, gaps = 0, missing = 0, dds_lost = 0, dropped = 0;
  std::uint32_t segments = 0;
  std::string error;  // last disk error ("" if none)
};

class Recorder {
 public:
  // Throws dds::DdsError on DDS setup failure, telemetry::idl errors on a bad IDL file.
  Recorder(dds::Node& node, const dds::ServiceContext& ctx, const RecorderSettings& settings);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Until stop() (or settings.max_seconds): handles discoveries. Returns after the writer thread
  // has written and flushed everything queued: the exit code, 0, or 1 if the recording could not
  // be (fully) written. From then on the process exits within 10 s whatever Fast DDS does.
  int run();
  void stop();
  RecorderSummary summary() const;

 private:
  struct ReaderKey {
    std::string topic;
    bool reliable = true;
    bool transient_local = false;
    bool exclusive = false;
    std::string representation;  // e.g. "0" (XCDR) or "0,2"
    std::string partitions;
    bool operator<(const ReaderKey& o) const;
  };
  // One DataReader and its listener. The listener only copies the sample into the queue.
  struct TopicReader : public fdds::DataReaderListener {
    Recorder* owner = nullptr;
    ReaderKey key;
    std::string type_name;
    fdds::Subscriber* subscriber = nullptr;
    fdds::DataReader* reader = nullptr;
    telemetry::RawSample sample;
    std::atomic<bool> shared_topic{false};  // another reader records the same topic
    std::atomic<int> matched{0};

    std::mutex take_mutex;  // the listener's takes vs the drain at stop (`sample` is shared)

    void on_data_available(fdds::DataReader* r) override;
    /// Takes every sample the reader holds into the queue; the newest one's source time.
    std::int64_t takeAll(fdds::DataReader* r);
    void paceReceive(std::int64_t newest_source_ns) const;
    void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) override;
    void on_requested_incompatible_qos(fdds::DataReader*,
                                       const fdds::RequestedIncompatibleQosStatus& s) override;
    void on_subscription_matched(fdds::DataReader*,
                                 const fdds::SubscriptionMatchedStatus& s) override {
      matched = s.current_count;
    }
  };
  struct Item {  // one entry of the DDS -> disk queue (trivially copyable: no allocation)
    TopicReader* reader = nullptr;  // nullptr: an event (events_[offset])
    std::array<char, 16> guid{};
    std::uint64_t seq = 0;
    std::int64_t source_ns = 0, reception_ns = 0;
    std::size_t offset = 0, size = 0;  // payload bytes in Queue::bytes, or the event's index
  };
  // The DDS -> disk queue: items, their payloads packed in one buffer, and events. The writer
  // thread swaps the whole queue with an empty one of the same capacity, so once the buffers
  // have grown a sample costs no heap allocation.
  struct Queue {
    std::vector<Item> items;
    std::vector<std::uint8_t> bytes;
    std::vector<telemetry::pb::Event> events;
    void clear() {
      items.clear();
      bytes.clear();
      events.clear();
    }
  };
  struct Discovery {
    telemetry::pb::WriterInfo info;
    ReaderKey key;
    std::uint32_t max_size = 0;
    std::vector<fdds::DataRepresentationId_t> representation;
  };
  class ParticipantListener;

  // DDS side (listener threads).
  void onWriterDiscovered(Discovery d);
  void enqueue(const Item& item, const std::uint8_t* payload);
  void enqueueEvent(telemetry::pb::Event ev);
  // Main thread.
  void handleDiscoveries();
  void createReader(const Discovery& d);
  bool topicWanted(const std::string& topic) const;
  // Writer thread.
  void writerLoop();
  void writeItem(const Item& item, const Queue& q, std::int64_t now);
  void writeRecord(const telemetry::pb::Record& rec, std::int64_t now);
  void diskError(std::int64_t now);
  void setState(msg::LifecycleState state, std::uint32_t code, const std::string& text);

  RecorderSettings s_;
  int domain_id_;
  std::string participant_profile_;
  // Writer thread: type name -> its TypeObjects, described once per type when its first writer
  // is discovered (empty type_objects: Fast DDS does not know the type; samples stay raw).
  std::map<std::string, telemetry::pb::TypeDefinition> type_defs_;

  fdds::DomainParticipant* participant_ = nullptr;  // records (readers only)
  std::unique_ptr<ParticipantListener> plistener_;
  std::map<std::string, fdds::Subscriber*> subscribers_;  // by partition set
  std::map<std::string, fdds::Topic*> topics_;
  std::map<std::string, std::shared_ptr<telemetry::RawPubSubType>> types_;
  std::map<ReaderKey, std::unique_ptr<TopicReader>> readers_;
  std::unique_ptr<dds::ServiceHealth>
      health_;  // cycles: samples received; overruns: dropped or missing

  // Discoveries, handed from the listener thread to run().
  std::mutex disc_mutex_;
  std::deque<Discovery> discoveries_;
  std::map<std::string, ReaderKey> writer_keys_;  // writer guid -> the reader that records it

  // DDS -> disk queue.
  std::mutex q_mutex_;
  std::condition_variable q_cv_;
  Queue queue_;
  std::atomic<std::uint64_t> queue_dropped_{0};
  std::atomic<std::uint64_t> dds_lost_{0};

  // run() / stop().
  std::mutex run_mutex_;
  std::condition_variable run_cv_;
  std::atomic<bool> stop_{false};

  // Writer thread state.
  std::thread writer_thread_;
  std::atomic<bool> writer_stop_{false};
  telemetry::pb::SegmentHeader pb_header_;
  std::unique_ptr<telemetry::SegmentWriter> files_;
  telemetry::GapTracker gaps_;
  telemetry::pb::Record scratch_;
  std::string guid_scratch_;              // 16 bytes: beyond std::string's small buffer, so reused
  std::uint64_t dropped_unreported_ = 0;  // samples lost while the disk failed, not yet in an event
  std::uint64_t dropped_disk_ = 0;        // all samples lost to disk errors
  std::uint64_t lost_buffer_reported_ = 0;  // SegmentWriter lost_samples already in a DROPPED event
  std::uint64_t queue_dropped_reported_ = 0;
  std::int64_t last_retry_ns_ = 0;
  std::string outage_error_;  // the error that began the current disk outage (its ERROR event)
  std::uint64_t overruns_reported_ = 0;  // summary dropped + missing already in Health

  mutable std::mutex status_mutex_;  // guards summary_
  RecorderSummary summary_;
};

// Health text of a disk error: "disk full: <directory>" (ENOSPC, EDQUOT) or "disk error: <the
// writer's message>".
std::string healthText(const telemetry::SegmentWriter& w, const std::string& directory);

// Error code published in Health.error_code with STATE_FAULT. (A full queue is no fault: its
// drops are logged, recorded as a DROPPED event and counted in Health.overruns.)
inline constexpr std::uint32_t kErrorDisk =
    1;  // cannot write the recording (disk full, unwritable)

}  // namespace hexapod::recorder
