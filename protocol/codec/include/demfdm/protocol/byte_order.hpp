#pragma once
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace demfdm::protocol {

// The wire is little-endian (SPEC.md "Byte order"). All multi-byte loads and stores go through these
// two functions, so a big-endian host only needs byteswaps here.
template <typename T>
inline void store_le(std::byte* out, T value) {
  static_assert(std::is_trivially_copyable_v<T>);
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(out, &value, sizeof(T));
  } else {
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    for (std::size_t i = 0; i < sizeof(T); ++i) out[i] = std::byte{raw[sizeof(T) - 1 - i]};
  }
}

template <typename T>
inline T load_le(const std::byte* in) {
  static_assert(std::is_trivially_copyable_v<T>);
  T value;
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(&value, in, sizeof(T));
  } else {
    unsigned char raw[sizeof(T)];
    for (std::size_t i = 0; i < sizeof(T); ++i) raw[i] = static_cast<unsigned char>(in[sizeof(T) - 1 - i]);
    std::memcpy(&value, raw, sizeof(T));
  }
  return value;
}

}  // namespace demfdm::protocol
