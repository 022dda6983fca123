#include "hexapod/telemetry/framing.hpp"

#include <array>

namespace hexapod::telemetry {
namespace {

std::array<std::uint32_t, 256> makeTable() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}

void putLe32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}

}  // namespace

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc) {
  static const std::array<std::uint32_t, 256> table = makeTable();
  const auto* p = static_cast<const unsigned char*>(data);
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i) crc = table[(crc ^ p[i]) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

void appendFrame(std::string& out, std::string_view payload) {
  out.append(kFrameMagic, sizeof kFrameMagic);
  putLe32(out, static_cast<std::uint32_t>(payload.size()));
  putLe32(out, crc32(payload.data(), payload.size()));
  out.append(payload.data(), payload.size());
}

}  // namespace hexapod::telemetry
