#pragma once
#include <cstddef>
#include <cstdint>
#include <span>

namespace demfdm::protocol {

// CRC-32C (Castagnoli): reflected polynomial 0x82F63B78, init 0xFFFFFFFF, final XOR 0xFFFFFFFF
// (RFC 3720, appendix B.4). Check value: crc32c("123456789") = 0xE3069283.
// `crc32c_update` continues a running CRC (pass the previous return value; start with crc32c_begin()).
inline constexpr std::uint32_t crc32c_begin() { return 0xFFFFFFFFu; }
std::uint32_t crc32c_update(std::uint32_t state, std::span<const std::byte> data);
inline constexpr std::uint32_t crc32c_end(std::uint32_t state) { return state ^ 0xFFFFFFFFu; }
inline std::uint32_t crc32c(std::span<const std::byte> data) {
  return crc32c_end(crc32c_update(crc32c_begin(), data));
}

}  // namespace demfdm::protocol
