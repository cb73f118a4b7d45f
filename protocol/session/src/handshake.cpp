#include "demfdm/protocol/handshake.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace demfdm::protocol {
namespace {
std::string range_text(Version a, Version b) { return fmt::format("{}.{}..{}.{}", a.major, a.minor, b.major, b.minor); }
}  // namespace

bool tokens_equal(std::string_view a, std::string_view b) noexcept {
  // Every byte of the longer string is compared and the differences OR-ed together, with no branch on the
  // data, so the time taken does not tell a guessing peer how many leading bytes it got right.
  const std::size_t n = std::max(a.size(), b.size());
  unsigned difference = a.size() == b.size() ? 0u : 1u;
  for (std::size_t i = 0; i < n; ++i) {
    const auto x = static_cast<unsigned char>(i < a.size() ? a[i] : 0);
    const auto y = static_cast<unsigned char>(i < b.size() ? b[i] : 0);
    difference |= static_cast<unsigned>(x ^ y);
  }
  return difference == 0;
}

std::optional<Version> choose_version(Version our_min, Version our_max, Version their_min, Version their_max) {
  const Version hi = std::min(our_max, their_max);
  const Version lo = std::max(our_min, their_min);
  if (hi < lo) return std::nullopt;
  return hi;
}

Hello accept_handshake(Channel& channel, const DemHandshakePolicy& policy, std::uint64_t& accepted) {
  Hello hello;
  channel.receive_as(hello);
  auto refuse = [&](ErrorCode code, const std::string& text) { throw ProtocolError(code, text, 0); };
  if (hello.role != Role::kFdm) {
    refuse(ErrorCode::kRoleConflict,
           fmt::format("HELLO claims role {}, but this side is the dem side; connect an fdm side", role_name(hello.role)));
  }
  // The empty token is never valid (SPEC.md section 4): a side without a token file accepts only itself.
  if (hello.token.empty() || !tokens_equal(hello.token, policy.token)) {
    refuse(ErrorCode::kBadToken,
           "session token does not match: give both sides the same --token-file (the orchestrator writes one per run)");
  }
  const auto chosen = choose_version(policy.min_version, policy.max_version, hello.min_version, hello.max_version);
  if (!chosen) {
    refuse(ErrorCode::kUnsupportedVersion,
           fmt::format("no common protocol version: fdm side ({}) supports {}, dem side ({}) supports {}",
                       hello.software, range_text(hello.min_version, hello.max_version), policy.software,
                       range_text(policy.min_version, policy.max_version)));
  }
  accepted = hello.capabilities & policy.supported_capabilities & capability::kAllKnown;
  mark_negotiated(channel, *chosen);
  Welcome welcome;
  welcome.version = *chosen;
  welcome.capabilities = accepted;
  welcome.software = policy.software;
  channel.send(welcome);
  return hello;
}

Welcome initiate_handshake(Channel& channel, const Hello& hello) {
  // HELLO carries our highest version in its header (SPEC.md section 4).
  channel.set_version(hello.max_version);
  channel.send(hello);
  Welcome welcome;
  channel.receive_as(welcome);
  auto refuse = [&](ErrorCode code, const std::string& text) { throw ProtocolError(code, text, 0); };
  if (welcome.role != Role::kDem) {
    refuse(ErrorCode::kRoleConflict, fmt::format("WELCOME claims role {}; this side is the fdm side", role_name(welcome.role)));
  }
  if (welcome.version < hello.min_version || hello.max_version < welcome.version) {
    refuse(ErrorCode::kUnsupportedVersion,
           fmt::format("dem side ({}) chose version {}.{}, outside this side's range {}", welcome.software,
                       welcome.version.major, welcome.version.minor, range_text(hello.min_version, hello.max_version)));
  }
  if ((welcome.capabilities & ~hello.capabilities) != 0) {
    refuse(ErrorCode::kMalformed, fmt::format("WELCOME accepts capabilities 0x{:x} that were not offered (0x{:x})",
                                              welcome.capabilities, hello.capabilities));
  }
  mark_negotiated(channel, welcome.version);
  return welcome;
}

}  // namespace demfdm::protocol
