// The recorder's writer thread: queue -> records on disk, gap detection, flush, disk errors.
#include <spdlog/spdlog.h>

#include <cerrno>
#include <chrono>

#include "recorder.hpp"

namespace hexapod::recorder {

using telemetry::wallClockNs;
using telemetry::pb::Event;
using telemetry::pb::Record;

std::string healthText(const telemetry::SegmentWriter& w, const std::string& dir) {
  if (w.lastErrno() == ENOSPC || w.lastErrno() == EDQUOT) return "disk full: " + dir;
  return "disk error: " + w.lastError();
}

void Recorder::writeRecord(const Record& rec, std::int64_t now) {
  if (!files_->ok()) {
    if (rec.has_sample()) ++dropped_unreported_, ++dropped_disk_;
    return;
  }
  if (files_->write(rec, now)) return;
  diskError(now);  // the SegmentWriter counts the samples it lost (stats().lost_samples)
}

void Recorder::diskError(std::int64_t now) {
  const std::string err = files_->lastError();
  spdlog::error(
      "recorder: {} -- the recording so far is kept intact up to its last whole record; "
      "retrying every {} s",
      err, s_.retry_interval_s);
  // Health text is 160 characters: the full path and message would lose their end, so the
  // operator reads the cause and the directory first (the log has the whole message).
  setState(msg::STATE_FAULT, kErrorDisk, healthText(*files_, s_.files.directory));
  if (outage_error_.empty()) outage_error_ = err;  // the failure itself, not a later retry's
  last_retry_ns_ = now;
}

void Recorder::writeItem(const Item& it, const Queue& q, std::int64_t now) {
  if (it.reader == nullptr) {
    const Event& ev = q.events[it.offset];
    if (ev.kind() == Event::WRITER_DISCOVERED) {
      files_->addWriter(ev.writer());
      const std::string& type = ev.writer().type_name();
      auto t = type_defs_.find(type);
      if (t == type_defs_.end()) {
        telemetry::pb::TypeDefinition def;
        std::string why;
        if (!telemetry::describeType(type, def, &why)) {
          spdlog::warn("recorder: type {} of topic {} is recorded undecodable: {}", type,
                       ev.writer().topic(), why);
        }
        t = type_defs_.emplace(type, std::move(def)).first;
      }
      if (t->second.type_objects_size() > 0 && files_->ok()) files_->addType(t->second, now);
    } else if (ev.kind() == Event::WRITER_REMOVED) {
      files_->addWriter(ev.writer());
    }
    scratch_.Clear();
    *scratch_.mutable_event() = ev;
    writeRecord(scratch_, now);
    return;
  }
  std::string& guid = guid_scratch_;
  guid.assign(it.guid.data(), it.guid.size());
  if (it.reader->shared_topic.load(std::memory_order_relaxed)) {
    // Several readers on this topic (writers with different QoS): each writer is recorded by the
    // reader made for its QoS only, so a sample is never recorded twice.
    std::lock_guard<std::mutex> l(disc_mutex_);
    auto k = writer_keys_.find(guid);
    if (k != writer_keys_.end() && (k->second < it.reader->key || it.reader->key < k->second))
      return;
  }
  const telemetry::SequenceObservation obs = gaps_.observe(guid, it.seq);
  if (obs.missing > 0) {
    Record gap;
    auto* ev = gap.mutable_event();
    ev->set_kind(Event::GAP);
    ev->set_time_ns(now);
    ev->set_topic(it.reader->key.topic);
    ev->set_writer_guid(guid);
    ev->set_first_missing(obs.missing_from);
    ev->set_count(obs.missing);
    writeRecord(gap, now);
    spdlog::warn("recorder: gap on {} writer {}: {} samples missing from sequence {}",
                 it.reader->key.topic, telemetry::guidToString(guid), obs.missing,
                 obs.missing_from);
  }
  if (!files_->ok()) {
    ++dropped_unreported_, ++dropped_disk_;
    return;
  }
  auto* s = scratch_.mutable_sample();  // reused: no allocation once the strings have grown
  s->set_topic(it.reader->key.topic);
  s->set_type_name(it.reader->type_name);
  s->set_writer_guid(guid);
  s->set_sequence(it.seq);
  s->set_source_ns(it.source_ns);
  s->set_reception_ns(it.reception_ns);
  s->set_payload(q.bytes.data() + it.offset, it.size);
  writeRecord(scratch_, now);
}

void Recorder::writerLoop() {
  Queue batch;
  batch.items.reserve(16384);
  batch.bytes.reserve(std::size_t{16384} * 256);
  while (true) {
    {
      std::unique_lock<std::mutex> l(q_mutex_);
      q_cv_.wait_for(l, std::chrono::milliseconds(10),
                     [&] { return writer_stop_.load() || queue_.items.size() >= 8192; });
      std::swap(batch, queue_);
    }
    const std::int64_t now = wallClockNs();
    for (const auto& it : batch.items) writeItem(it, batch, now);
    const bool last_round = writer_stop_.load() && batch.items.empty();
    batch.clear();

    const std::uint64_t qd = queue_dropped_.load();
    if (qd > queue_dropped_reported_ && files_->ok()) {
      Record r;
      auto* ev = r.mutable_event();
      ev->set_kind(Event::DROPPED);
      ev->set_time_ns(now);
      ev->set_count(qd - queue_dropped_reported_);
      ev->set_message("recorder queue full (" + std::to_string(s_.queue_max_samples) + " samples)");
      spdlog::error("recorder: {} samples dropped: queue full", qd - queue_dropped_reported_);
      queue_dropped_reported_ = qd;
      writeRecord(r, now);
    }
    if (files_->ok()) {
      if (!files_->flush(now, last_round)) diskError(now);
    } else if (now - last_retry_ns_ >= static_cast<std::int64_t>(s_.retry_interval_s * 1e9) ||
               last_round) {
      last_retry_ns_ = now;
      // The error that began the outage (a failed retry's own error names a file that is gone).
      const std::string old_error = outage_error_.empty() ? files_->lastError() : outage_error_;
      if (files_->reopen(now)) {
        outage_error_.clear();
        spdlog::warn("recorder: writing again to {}; {} samples lost while the disk failed",
                     files_->currentFile(), dropped_unreported_);
        Record r;
        auto* ev = r.mutable_event();
        ev->set_kind(Event::ERROR);
        ev->set_time_ns(now);
        ev->set_message(old_error);
        files_->write(r, now);
        // Lost: samples that arrived while the file was unusable, and those that were in the
        // write buffer when the write failed.
        const std::uint64_t lost_buffer = files_->stats().lost_samples - lost_buffer_reported_;
        lost_buffer_reported_ = files_->stats().lost_samples;
        dropped_unreported_ += lost_buffer;
        ev->set_kind(Event::DROPPED);
        ev->set_count(dropped_unreported_);
        ev->set_message("samples lost while the recording could not be written");
        files_->write(r, now);
        setState(msg::STATE_ENABLED, 0,
                 "recording to " + files_->currentFile() + " (after a disk error)");
        dropped_unreported_ = 0;
      }
    }
    {
      std::lock_guard<std::mutex> l(status_mutex_);
      summary_.samples = files_->stats().samples;
      summary_.segments = files_->stats().segments;
      summary_.writers = gaps_.writers().size();
      summary_.gaps = gaps_.totalGaps();
      summary_.missing = gaps_.totalMissing();
      summary_.dds_lost = dds_lost_.load();
      summary_.dropped = queue_dropped_.load() + dropped_disk_ + files_->stats().lost_samples;
      if (!files_->lastError().empty()) summary_.error = files_->lastError();
      const std::uint64_t overruns = summary_.dropped + summary_.missing;
      if (overruns > overruns_reported_) health_->overrun(overruns - overruns_reported_);
      overruns_reported_ = overruns;
    }
    if (last_round) break;
  }
  files_->close();
}

}  // namespace hexapod::recorder
