#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>

#include "demfdm/protocol/error_code.hpp"

namespace demfdm::protocol {

// Thrown for any protocol violation or transport failure: decoding, framing, handshake, state machine,
// time-outs, a vanished peer. Servers catch it, send an ERROR frame when they still can, print one
// `error:` line and exit 3.
class ProtocolError : public std::runtime_error {
 public:
  ProtocolError(ErrorCode code, std::string message, std::uint64_t cycle = kNoCycle)
      : std::runtime_error(std::move(message)), code_(code), cycle_(cycle) {}

  static constexpr std::uint64_t kNoCycle = ~std::uint64_t{0};

  ErrorCode code() const noexcept { return code_; }
  std::uint64_t cycle() const noexcept { return cycle_; }
  bool has_cycle() const noexcept { return cycle_ != kNoCycle; }

 private:
  ErrorCode code_;
  std::uint64_t cycle_;
};

}  // namespace demfdm::protocol
