#include "hexapod/telemetry/writer.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>

#include "hexapod/telemetry/framing.hpp"

namespace hexapod::telemetry {

std::int64_t wallClockNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string makeRecordingId(std::int64_t wall_ns) {
  const std::time_t t = static_cast<std::time_t>(wall_ns / 1000000000);
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d%02d%02dT%02d%02d%02d-%d", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(::getpid()));
  return buf;
}

SegmentWriter::SegmentWriter(SegmentWriterOptions options, pb::SegmentHeader header_template,
                             std::int64_t now)
    : opt_(std::move(options)), header_template_(std::move(header_template)) {
  recording_id_ = header_template_.recording_id().empty() ? makeRecordingId(wallClockNs())
                                                          : header_template_.recording_id();
  for (const auto& t : header_template_.types()) types_[t.type_name()] = t;
  header_template_.clear_types();
  buffer_.reserve(opt_.buffer_bytes + 4096);
  std::error_code ec;
  std::filesystem::create_directories(opt_.directory, ec);
  if (ec) {
    errno_ = ec.value();
    error_ = "cannot create recording directory '" + opt_.directory + "': " + ec.message();
    return;
  }
  openSegment(now);
}

SegmentWriter::~SegmentWriter() { close(); }

void SegmentWriter::fail(const std::string& what, int err) {
  error_ = what + ": " + std::strerror(err);
  errno_ = err;
  if (fd_ >= 0) {
    // Keep the file intact: cut back to the last whole record written out.
    if (::ftruncate(fd_, static_cast<off_t>(file_bytes_)) != 0) {
      error_ += " (and truncating back to the last whole record failed: " +
                std::string(std::strerror(errno)) + ")";
    }
    ::close(fd_);
    fd_ = -1;
    // Not even its header made it (a retry on a full disk): no empty segment is left behind
    // for readers to trip over, one per retry.
    if (file_bytes_ == 0 && ::unlink(current_path_.c_str()) == 0) {
      --stats_.segments;
      previous_name_ = previous_kept_;
    }
  }
  buffer_.clear();
  stats_.lost_samples += buffered_samples_;
  stats_.samples -= buffered_samples_;
  buffered_samples_ = 0;
}

bool SegmentWriter::writeOut() {
  if (fd_ < 0) return false;
  std::size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      // Records in the buffer are lost; count them roughly as the unwritten records.
      fail("writing " + current_path_ + " failed", e);
      return false;
    }
    if (n == 0) {
      fail("writing " + current_path_ + " failed", ENOSPC);
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  file_bytes_ += done;
  buffer_.clear();
  buffered_samples_ = 0;
  return true;
}

bool SegmentWriter::openSegment(std::int64_t now_ns) {
  char name[64];
  std::snprintf(name, sizeof name, "-%05u.hxr", next_index_);
  const std::string file = opt_.prefix + "-" + recording_id_ + name;
  const std::string path = (std::filesystem::path(opt_.directory) / file).string();
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    errno_ = errno;
    error_ = "cannot create segment " + path + ": " + std::strerror(errno_);
    return false;
  }
  fd_ = fd;
  error_.clear();
  current_path_ = path;
  file_bytes_ = 0;
  segment_bytes_ = 0;
  segment_records_ = 0;
  segment_opened_ns_ = now_ns;
  last_flush_ns_ = now_ns;
  first_sample_ns_ = last_sample_ns_ = 0;
  topic_counts_.clear();
  ++stats_.segments;

  pb::Record rec;
  pb::SegmentHeader* h = rec.mutable_header();
  *h = header_template_;
  h->set_format_version(kFormatVersion);
  h->set_segment_index(next_index_);
  h->set_created_ns(now_ns);
  h->set_recording_id(recording_id_);
  h->set_previous_segment(previous_name_);
  for (const auto& [name_, t] : types_) *h->add_types() = t;
  for (const auto& [guid, w] : writers_) *h->add_writers() = w;
  ++next_index_;
  previous_kept_ = previous_name_;
  previous_name_ = file;
  rec.SerializeToString(&scratch_);
  appendFrame(buffer_, scratch_);
  segment_bytes_ += kFrameHeaderSize + scratch_.size();
  ++segment_records_;
  // The header goes to disk at once so that even an empty segment is readable.
  if (!writeOut()) return false;
  appendIndex(false);
  return true;
}

void SegmentWriter::appendIndex(bool closed) {
  pb::IndexEntry e;
  e.set_segment(std::filesystem::path(current_path_).filename().string());
  e.set_segment_index(next_index_ - 1);
  e.set_first_ns(first_sample_ns_);
  e.set_last_ns(last_sample_ns_);
  e.set_records(segment_records_);
  e.set_bytes(segment_bytes_);
  e.set_closed(closed);
  for (const auto& [topic, tc] : topic_counts_) {
    auto* t = e.add_topics();
    t->set_topic(topic);
    t->set_type_name(tc.first);
    t->set_samples(tc.second);
  }
  std::string payload, frame;
  e.SerializeToString(&payload);
  appendFrame(frame, payload);
  const std::string path = (std::filesystem::path(opt_.directory) / "index.hxi").string();
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return;  // the index is an aid: segments are readable without it
  struct stat st {};
  const bool sized = ::fstat(fd, &st) == 0;
  const ssize_t n = ::write(fd, frame.data(), frame.size());
  if (sized && static_cast<std::size_t>(n) != frame.size()) {
    // Disk full: cut a partial frame off again, or the entries appended after the disk has
    // space again would follow a torn one.
    if (::ftruncate(fd, st.st_size) != 0) {
      // Nothing more to do: readers skip a torn entry, and segments are readable without it.
    }
  }
  ::close(fd);
}

bool SegmentWriter::closeSegment(std::int64_t now_ns) {
  if (fd_ < 0) return false;
  pb::Record rec;
  auto* ev = rec.mutable_event();
  ev->set_kind(pb::Event::SEGMENT_CLOSED);
  ev->set_time_ns(now_ns);
  rec.SerializeToString(&scratch_);
  appendFrame(buffer_, scratch_);
  segment_bytes_ += kFrameHeaderSize + scratch_.size();
  ++segment_records_;
  bool good = writeOut();
  if (good && opt_.fsync_on_rotate) ::fdatasync(fd_);
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  if (good) appendIndex(true);
  return good;
}

void SegmentWriter::addType(const pb::TypeDefinition& type, std::int64_t now_ns) {
  auto it = types_.find(type.type_name());
  if (it != types_.end() && it->second.SerializeAsString() == type.SerializeAsString()) return;
  types_[type.type_name()] = type;
  pb::Record rec;
  *rec.mutable_type() = type;
  write(rec, now_ns);
}

void SegmentWriter::addWriter(const pb::WriterInfo& writer) {
  if (writer.removed()) {
    writers_.erase(writer.guid());
  } else {
    writers_[writer.guid()] = writer;
  }
}

bool SegmentWriter::write(const pb::Record& record, std::int64_t now_ns) {
  if (fd_ < 0) {
    ++stats_.failed_records;
    if (record.has_sample()) ++stats_.lost_samples;
    return false;
  }
  const bool too_old =
      opt_.max_segment_seconds > 0 &&
      now_ns - segment_opened_ns_ > static_cast<std::int64_t>(opt_.max_segment_seconds * 1e9);
  if ((segment_bytes_ >= opt_.max_segment_bytes || too_old) && segment_records_ > 1) {
    if (!closeSegment(now_ns) || !openSegment(now_ns)) {
      ++stats_.failed_records;
      if (record.has_sample()) ++stats_.lost_samples;
      return false;
    }
  }
  record.SerializeToString(&scratch_);
  appendFrame(buffer_, scratch_);
  segment_bytes_ += kFrameHeaderSize + scratch_.size();
  ++segment_records_;
  ++stats_.records;
  stats_.bytes += kFrameHeaderSize + scratch_.size();
  if (record.has_sample()) {
    ++stats_.samples;
    ++buffered_samples_;
    const auto& s = record.sample();
    if (first_sample_ns_ == 0) first_sample_ns_ = s.reception_ns();
    last_sample_ns_ = s.reception_ns();
    auto& tc = topic_counts_[s.topic()];
    tc.first = s.type_name();
    ++tc.second;
  }
  if (buffer_.size() >= opt_.buffer_bytes) return writeOut();
  return flush(now_ns, false);
}

bool SegmentWriter::flush(std::int64_t now_ns, bool force) {
  if (fd_ < 0) return false;
  if (!force && now_ns - last_flush_ns_ < static_cast<std::int64_t>(opt_.flush_interval_s * 1e9)) {
    return true;
  }
  last_flush_ns_ = now_ns;
  return buffer_.empty() ? true : writeOut();
}

bool SegmentWriter::reopen(std::int64_t now_ns) {
  if (ok()) return true;
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  std::error_code ec;
  std::filesystem::create_directories(opt_.directory, ec);
  if (ec) {
    errno_ = ec.value();
    error_ = "cannot create recording directory '" + opt_.directory + "': " + ec.message();
    return false;
  }
  return openSegment(now_ns);
}

void SegmentWriter::close() {
  if (fd_ >= 0) closeSegment(last_flush_ns_);
}

}  // namespace hexapod::telemetry
