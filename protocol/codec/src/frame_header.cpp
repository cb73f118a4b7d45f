#include "demfdm/protocol/frame_header.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "demfdm/protocol/byte_order.hpp"
#include "demfdm/protocol/protocol_error.hpp"

namespace demfdm::protocol {

void encode_frame_header(const FrameHeader& h, std::span<std::byte, kHeaderBytes> out) {
  std::byte* p = out.data();
  std::copy(kMagic.begin(), kMagic.end(), p);
  store_le<std::uint8_t>(p + 4, h.version_major);
  store_le<std::uint8_t>(p + 5, h.version_minor);
  store_le<std::uint16_t>(p + 6, h.message_type);
  store_le<std::uint16_t>(p + 8, h.flags);
  store_le<std::uint16_t>(p + 10, 0);
  store_le<std::uint32_t>(p + 12, h.payload_length);
  store_le<std::uint64_t>(p + 16, h.cycle);
  store_le<std::uint32_t>(p + 24, h.checksum);
  store_le<std::uint32_t>(p + 28, h.sequence);
}

FrameHeader decode_frame_header(std::span<const std::byte, kHeaderBytes> in, std::uint32_t max_payload) {
  const std::byte* p = in.data();
  if (!std::equal(kMagic.begin(), kMagic.end(), p)) {
    throw ProtocolError(ErrorCode::kBadMagic, "frame does not start with magic \"DMFD\"");
  }
  FrameHeader h;
  h.version_major = load_le<std::uint8_t>(p + 4);
  h.version_minor = load_le<std::uint8_t>(p + 5);
  h.message_type = load_le<std::uint16_t>(p + 6);
  h.flags = load_le<std::uint16_t>(p + 8);
  const auto reserved = load_le<std::uint16_t>(p + 10);
  h.payload_length = load_le<std::uint32_t>(p + 12);
  h.cycle = load_le<std::uint64_t>(p + 16);
  h.checksum = load_le<std::uint32_t>(p + 24);
  h.sequence = load_le<std::uint32_t>(p + 28);
  if (reserved != 0) {
    throw ProtocolError(ErrorCode::kMalformed, fmt::format("frame header reserved field is {} (must be 0)", reserved),
                        h.cycle);
  }
  if ((h.flags & ~kKnownFlags) != 0) {
    throw ProtocolError(ErrorCode::kMalformed, fmt::format("frame header has unknown flag bits 0x{:04x}", h.flags),
                        h.cycle);
  }
  if (h.payload_length > max_payload) {
    throw ProtocolError(ErrorCode::kFrameTooLarge,
                        fmt::format("declared payload length {} exceeds the limit of {} bytes", h.payload_length,
                                    max_payload),
                        h.cycle);
  }
  return h;
}

}  // namespace demfdm::protocol
