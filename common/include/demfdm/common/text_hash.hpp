#pragma once
#include <cstdint>
#include <string>
#include <string_view>

namespace demfdm {

// 64-bit FNV-1a hash (Fowler–Noll–Vo, offset basis 14695981039346656037, prime 1099511628211) of the bytes of
// `text`. Stable across platforms and builds: used to compare scenarios between the two solver processes and
// stamped into output files.
std::uint64_t fnv1a_64(std::string_view text) noexcept;

// The hash as 16 lower-case hex digits (zero padded), the form written to files and logs.
std::string hash_hex(std::uint64_t hash);

}  // namespace demfdm
