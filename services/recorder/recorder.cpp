#include "recorder.hpp"

#include "listeners.hpp"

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
  dds::addSecurity(pqos, ctx.node);  // the same identity as its Node (DDS-Security)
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
    health_ = std::make_unique<dds::ServiceHealth>(node, ctx.name, ctx.heartbeat_hz,
                                                   ctx.clock_offset_warn_s);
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
    setState(msg::STATE_FAULT, kErrorDisk, healthText(*files_, s_.files.directory));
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
    if (health_) health_->alive();  // the systemd watchdog is fed while this loop goes round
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
  // What DDS has accepted (and acknowledged to reliable writers) but the listener had not taken
  // yet is recorded too: on a loaded machine the receive thread runs hundreds of samples behind.
  for (auto& [key, r] : readers_) {
    if (!r->reader) continue;
    r->reader->set_listener(nullptr);
    r->takeAll(r->reader);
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
