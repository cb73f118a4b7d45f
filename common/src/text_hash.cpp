#include "demfdm/common/text_hash.hpp"

#include <fmt/format.h>

namespace demfdm {

std::uint64_t fnv1a_64(std::string_view text) noexcept {
  // FNV-1a: xor the byte in, then multiply by the FNV prime (Fowler, Noll & Vo; IETF draft-eastlake-fnv).
  std::uint64_t hash = 14695981039346656037ull;
  for (const char c : text) {
    hash ^= static_cast<std::uint8_t>(c);
    hash *= 1099511628211ull;
  }
  return hash;
}

std::string hash_hex(std::uint64_t hash) { return fmt::format("{:016x}", hash); }

}  // namespace demfdm
