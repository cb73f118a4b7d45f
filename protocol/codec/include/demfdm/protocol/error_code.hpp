#pragma once
#include <cstdint>
#include <string_view>

namespace demfdm::protocol {

// Error codes carried by ERROR frames and by ProtocolError (protocol/SPEC.md, section "Error codes").
// Values are part of the wire contract: never renumber, only append.
enum class ErrorCode : std::uint32_t {
  kNone = 0,
  kBadMagic = 1,            // first four bytes are not "DMFD"
  kUnsupportedVersion = 2,  // no common version, or a frame with a major version not negotiated
  kBadToken = 3,            // session token does not match
  kUnknownMessage = 4,      // message type unknown and not flagged optional
  kTruncated = 5,           // frame or payload shorter than its fields require
  kFrameTooLarge = 6,       // declared payload length over the limit
  kChecksumMismatch = 7,    // CRC-32C does not match
  kNonFinite = 8,           // NaN or Inf in a floating-point field
  kCountMismatch = 9,       // node or segment count differs from the interface definition
  kCycleOrder = 10,         // cycle number not the one expected
  kUnexpectedMessage = 11,  // known message type that is not allowed in the current state
  kTimeout = 12,            // peer silent longer than the I/O timeout
  kRoleConflict = 13,       // both sides claim the same role
  kPeerClosed = 14,         // connection closed mid-session
  kMalformed = 15,          // a field value outside its allowed set (reserved bits, bad enum, bad index)
  kPeerFailure = 16,        // the peer hit a numerical or runtime failure and stops
  kSequenceGap = 17,        // frame sequence number skipped or repeated
  kInternal = 18,           // bug on the sending side
};

// Stable lower-case name, used in `error:` lines and SPEC.md.
std::string_view error_code_name(ErrorCode code);

}  // namespace demfdm::protocol
