#include "hexapod/telemetry/framing.hpp"

#include <zlib.h>

#include <algorithm>

namespace hexapod::telemetry {
namespace {

void putLe32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}

}  // namespace

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc) {
  // zlib's CRC-32 (the same polynomial and conditioning; Python's zlib.crc32 reads the files):
  // several times faster than a byte-wise table, it was 3 % of the recorder's CPU before.
  const auto* p = static_cast<const Bytef*>(data);
  uLong c = crc;
  while (size > 0) {
    const uInt n = static_cast<uInt>(std::min<std::size_t>(size, 1u << 30));
    c = ::crc32(c, p, n);
    p += n;
    size -= n;
  }
  return static_cast<std::uint32_t>(c);
}

void appendFrame(std::string& out, std::string_view payload) {
  out.append(kFrameMagic, sizeof kFrameMagic);
  putLe32(out, static_cast<std::uint32_t>(payload.size()));
  putLe32(out, crc32(payload.data(), payload.size()));
  out.append(payload.data(), payload.size());
}

}  // namespace hexapod::telemetry
