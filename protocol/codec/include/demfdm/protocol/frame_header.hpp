#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace demfdm::protocol {

// Frame header layout, protocol/SPEC.md section "Framing". All fields little-endian.
//   offset size field
//   0      4    magic            bytes 'D' 'M' 'F' 'D'
//   4      1    version_major
//   5      1    version_minor
//   6      2    message_type
//   8      2    flags            bit 0: optional (a receiver that does not know the type skips it)
//   10     2    reserved         must be 0
//   12     4    payload_length   bytes after the header, at most kMaxPayloadBytes
//   16     8    cycle            coupling cycle the frame belongs to (0 before the first cycle)
//   24     4    checksum         CRC-32C (Castagnoli) of header-with-this-field-zero followed by payload
//   28     4    sequence         per-direction frame counter, 0 for the first frame a side sends
inline constexpr std::size_t kHeaderBytes = 32;
inline constexpr std::uint32_t kMaxPayloadBytes = 16u * 1024u * 1024u;
// Largest payload a receiver accepts before the handshake is complete (SPEC.md section 2.1): HELLO, WELCOME
// and ERROR need at most 4.2 KiB, and an unauthenticated peer must not make the receiver allocate more.
inline constexpr std::uint32_t kMaxHandshakePayloadBytes = 64u * 1024u;
inline constexpr std::array<std::byte, 4> kMagic = {std::byte{'D'}, std::byte{'M'}, std::byte{'F'},
                                                    std::byte{'D'}};
inline constexpr std::uint16_t kFlagOptional = 0x0001;
inline constexpr std::uint16_t kKnownFlags = kFlagOptional;

struct FrameHeader {
  std::uint8_t version_major = 0;
  std::uint8_t version_minor = 0;
  std::uint16_t message_type = 0;
  std::uint16_t flags = 0;
  std::uint32_t payload_length = 0;
  std::uint64_t cycle = 0;
  std::uint32_t checksum = 0;
  std::uint32_t sequence = 0;
};

// Writes the header's 32 bytes (checksum field as given).
void encode_frame_header(const FrameHeader& header, std::span<std::byte, kHeaderBytes> out);

// Reads and validates the fixed fields a transport needs before it reads the payload: magic, reserved
// field zero, unknown flag bits clear, payload length within `max_payload`. Throws ProtocolError
// (kBadMagic, kMalformed, kFrameTooLarge). Does not check the checksum (that needs the payload).
FrameHeader decode_frame_header(std::span<const std::byte, kHeaderBytes> in,
                                std::uint32_t max_payload = kMaxPayloadBytes);

}  // namespace demfdm::protocol
