#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "demfdm/protocol/channel.hpp"
#include "demfdm/protocol/messages.hpp"

namespace demfdm::protocol {

// Compares two session tokens in time that depends on their lengths only, not on where they differ.
bool tokens_equal(std::string_view a, std::string_view b) noexcept;

// The highest version inside both ranges (SPEC.md section 4), or none.
std::optional<Version> choose_version(Version our_min, Version our_max, Version their_min, Version their_max);

// What a DEM side accepts in a handshake.
struct DemHandshakePolicy {
  std::string token;
  Version min_version = kMinProtocolVersion;
  Version max_version = kProtocolVersion;
  std::uint64_t supported_capabilities = 0;
  std::string software;
};

// DEM side: receives HELLO, checks role, token and versions (throwing ProtocolError on failure, which the
// caller reports with an ERROR frame), replies WELCOME, and marks the channel negotiated. Returns the HELLO and
// fills `accepted` with the capabilities both sides use.
Hello accept_handshake(Channel& channel, const DemHandshakePolicy& policy, std::uint64_t& accepted);

// FDM side: sends HELLO, receives WELCOME (or the peer's ERROR as PeerReportedError), checks the reply
// (role, chosen version within our range, capabilities a subset of the offer) and marks the channel negotiated.
Welcome initiate_handshake(Channel& channel, const Hello& hello);

}  // namespace demfdm::protocol
