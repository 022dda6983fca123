#include "hexapod/telemetry/reader.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "hexapod/telemetry/framing.hpp"

namespace hexapod::telemetry {
namespace {

std::uint32_t le32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

}  // namespace

std::string ReadIssue::describe() const {
  std::string s = file + ": offset " + std::to_string(offset) + ": " + message;
  if (skipped_bytes > 0) s += " (skipped " + std::to_string(skipped_bytes) + " bytes)";
  return s;
}

FrameReader::FrameReader(const std::string& path) : path_(path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw FileError(path + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    throw FileError(path + ": cannot stat: " + std::strerror(e));
  }
  size_ = static_cast<std::uint64_t>(st.st_size);
  if (size_ > 0) {
    void* m = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
    if (m == MAP_FAILED) {
      const int e = errno;
      ::close(fd);
      throw FileError(path + ": cannot map: " + std::strerror(e));
    }
    ::madvise(m, size_, MADV_SEQUENTIAL);
    data_ = static_cast<const unsigned char*>(m);
  }
  ::close(fd);
}

FrameReader::~FrameReader() {
  if (data_ != nullptr) ::munmap(const_cast<unsigned char*>(data_), size_);
}

bool FrameReader::frameAt(std::uint64_t pos, std::string_view& payload, std::string& why,
                          bool& truncated) const {
  truncated = false;
  const std::uint64_t left = size_ - pos;
  if (left < kFrameHeaderSize) {
    if (std::memcmp(data_ + pos, kFrameMagic, std::min<std::uint64_t>(left, 4)) == 0) {
      truncated = true;
      why = "truncated record header (" + std::to_string(left) + " bytes at end of file)";
    } else {
      why = "bad record magic";
    }
    return false;
  }
  if (std::memcmp(data_ + pos, kFrameMagic, 4) != 0) {
    why = "bad record magic";
    return false;
  }
  const std::uint32_t len = le32(data_ + pos + 4);
  const std::uint32_t crc = le32(data_ + pos + 8);
  if (len > kMaxRecordBytes) {
    why = "impossible record length " + std::to_string(len);
    return false;
  }
  if (len > left - kFrameHeaderSize) {
    truncated = true;
    why = "truncated record (length " + std::to_string(len) + ", " +
          std::to_string(left - kFrameHeaderSize) + " bytes left in file)";
    return false;
  }
  const unsigned char* p = data_ + pos + kFrameHeaderSize;
  if (crc32(p, len) != crc) {
    why = "CRC mismatch in record of length " + std::to_string(len);
    return false;
  }
  payload = std::string_view(reinterpret_cast<const char*>(p), len);
  return true;
}

std::uint64_t FrameReader::resync(std::uint64_t from) const {
  for (std::uint64_t pos = from; pos + 4 <= size_; ++pos) {
    const void* hit = std::memchr(data_ + pos, kFrameMagic[0], size_ - pos);
    if (hit == nullptr) break;
    pos = static_cast<std::uint64_t>(static_cast<const unsigned char*>(hit) - data_);
    if (pos + 4 > size_) break;
    std::string_view payload;
    std::string why;
    bool truncated = false;
    if (frameAt(pos, payload, why, truncated)) return pos;
  }
  return size_;
}

bool FrameReader::next(std::string_view& payload, std::uint64_t& offset) {
  while (pos_ < size_) {
    std::string why;
    bool truncated = false;
    if (frameAt(pos_, payload, why, truncated)) {
      offset = pos_;
      pos_ += kFrameHeaderSize + payload.size();
      return true;
    }
    const std::uint64_t next = resync(pos_ + 1);
    ReadIssue issue;
    issue.file = path_;
    issue.offset = pos_;
    issue.skipped_bytes = next - pos_;
    // A cut-off record with nothing valid behind it is the normal result of a crash.
    issue.kind =
        (truncated && next == size_) ? ReadIssue::Kind::TruncatedTail : ReadIssue::Kind::Corrupt;
    issue.message = why;
    issues_.push_back(std::move(issue));
    pos_ = next;
  }
  return false;
}

void FrameReader::reject(std::uint64_t offset, const std::string& message) {
  ReadIssue issue;
  issue.file = path_;
  issue.offset = offset;
  issue.message = message;
  issues_.push_back(std::move(issue));
}

bool SegmentReader::next(pb::Record& record, std::uint64_t* offset) {
  std::string_view payload;
  std::uint64_t at = 0;
  while (frames_.next(payload, at)) {
    if (record.ParseFromArray(payload.data(), static_cast<int>(payload.size()))) {
      if (offset != nullptr) *offset = at;
      return true;
    }
    frames_.reject(at, "record with a valid CRC does not parse as hexapod.telemetry.pb.Record");
  }
  return false;
}

std::vector<std::string> listSegments(const std::string& file_or_dir) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  std::error_code ec;
  if (fs::is_directory(file_or_dir, ec)) {
    for (const auto& e : fs::directory_iterator(file_or_dir, ec)) {
      if (e.is_regular_file() && e.path().extension() == ".hxr") out.push_back(e.path().string());
    }
    std::sort(out.begin(), out.end());
    if (ec) throw FileError(file_or_dir + ": cannot list: " + ec.message());
  } else if (fs::exists(file_or_dir, ec)) {
    out.push_back(file_or_dir);
  } else {
    throw FileError(file_or_dir + ": no such file or directory");
  }
  return out;
}

}  // namespace hexapod::telemetry
