#pragma once
// Record framing of hexapod recordings (segments and the index):
//   magic "HXR1" | uint32 LE payload length | uint32 LE CRC-32 (IEEE, zlib-compatible) of the
//   payload | payload (one serialized hexapod.telemetry.pb.Record or IndexEntry).
// The magic lets a reader resynchronise after a corrupted record; the CRC detects damage.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace hexapod::telemetry {

inline constexpr char kFrameMagic[4] = {'H', 'X', 'R', '1'};
inline constexpr std::size_t kFrameHeaderSize = 12;
inline constexpr std::uint32_t kMaxRecordBytes = 64u << 20;  // larger lengths are corruption

// CRC-32 (polynomial 0xEDB88320, as zlib's crc32). Pass the previous result to continue.
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);

// Appends one frame holding `payload` to `out`.
void appendFrame(std::string& out, std::string_view payload);

}  // namespace hexapod::telemetry
