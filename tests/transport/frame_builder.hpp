#pragma once
// Frames for transport tests: a valid header (checksum left 0; transports do not check it) and a payload
// whose bytes depend on their position and a seed, so a shifted, dropped or repeated byte is detected.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "demfdm/protocol/frame_header.hpp"

namespace demfdm::protocol::transport_test {

inline std::byte pattern_byte(std::size_t index, std::uint32_t seed) {
  const std::uint64_t x = (index + 1) * 0x9E3779B97F4A7C15ull ^ (std::uint64_t{seed} * 0xBF58476D1CE4E5B9ull);
  return std::byte{static_cast<unsigned char>((x >> 29) ^ (x >> 7))};
}

inline std::vector<std::byte> make_frame(std::uint32_t payload_length, std::uint32_t seed, std::uint64_t cycle = 0) {
  std::vector<std::byte> frame(kHeaderBytes + payload_length);
  FrameHeader header;
  header.version_major = 1;
  header.message_type = 0x0101;
  header.payload_length = payload_length;
  header.cycle = cycle;
  header.sequence = seed;
  encode_frame_header(header, std::span<std::byte, kHeaderBytes>(frame.data(), kHeaderBytes));
  for (std::uint32_t i = 0; i < payload_length; ++i) frame[kHeaderBytes + i] = pattern_byte(i, seed);
  return frame;
}

// Only a header, declaring `declared_length` payload bytes that do not follow.
inline std::vector<std::byte> make_header_only(std::uint32_t declared_length) {
  std::vector<std::byte> frame(kHeaderBytes);
  FrameHeader header;
  header.version_major = 1;
  header.message_type = 0x0101;
  header.payload_length = declared_length;
  encode_frame_header(header, std::span<std::byte, kHeaderBytes>(frame.data(), kHeaderBytes));
  return frame;
}

}  // namespace demfdm::protocol::transport_test
