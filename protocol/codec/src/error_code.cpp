#include "demfdm/protocol/error_code.hpp"

namespace demfdm::protocol {

std::string_view error_code_name(ErrorCode code) {
  switch (code) {
    case ErrorCode::kNone: return "none";
    case ErrorCode::kBadMagic: return "bad_magic";
    case ErrorCode::kUnsupportedVersion: return "unsupported_version";
    case ErrorCode::kBadToken: return "bad_token";
    case ErrorCode::kUnknownMessage: return "unknown_message";
    case ErrorCode::kTruncated: return "truncated";
    case ErrorCode::kFrameTooLarge: return "frame_too_large";
    case ErrorCode::kChecksumMismatch: return "checksum_mismatch";
    case ErrorCode::kNonFinite: return "non_finite";
    case ErrorCode::kCountMismatch: return "count_mismatch";
    case ErrorCode::kCycleOrder: return "cycle_order";
    case ErrorCode::kUnexpectedMessage: return "unexpected_message";
    case ErrorCode::kTimeout: return "timeout";
    case ErrorCode::kRoleConflict: return "role_conflict";
    case ErrorCode::kPeerClosed: return "peer_closed";
    case ErrorCode::kMalformed: return "malformed";
    case ErrorCode::kPeerFailure: return "peer_failure";
    case ErrorCode::kSequenceGap: return "sequence_gap";
    case ErrorCode::kInternal: return "internal";
  }
  return "unknown_error_code";
}

}  // namespace demfdm::protocol
