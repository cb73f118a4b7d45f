#include "demfdm/protocol/crc32c.hpp"

#include <array>
#include <cstring>

#if defined(__SSE4_2__)
#include <nmmintrin.h>
#endif

namespace demfdm::protocol {
namespace {

constexpr std::uint32_t kPolynomial = 0x82F63B78u;  // reflected Castagnoli polynomial

using Table = std::array<std::uint32_t, 256>;

// Slicing-by-8 tables (Intel's "slicing-by-8" method, Kounavis & Berry 2005) for hosts without SSE4.2.
// kTables[0] is also the bytewise table the shift operators below are built from.
constexpr std::array<Table, 8> make_tables() {
  std::array<Table, 8> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ kPolynomial : c >> 1;
    t[0][i] = c;
  }
  for (std::uint32_t i = 0; i < 256; ++i) {
    for (int s = 1; s < 8; ++s) t[s][i] = (t[s - 1][i] >> 8) ^ t[0][t[s - 1][i] & 0xFFu];
  }
  return t;
}
constexpr auto kTables = make_tables();

#if defined(__SSE4_2__)

// Three independent crc32 streams over three adjacent blocks of one buffer, joined afterwards (Gopal et al.,
// "Fast CRC Computation for iSCSI Polynomial Using CRC32 Instruction", Intel 2011; the table-driven join is
// Mark Adler's crc32c.c, 2013). The instruction has a latency of three cycles but can start one per cycle, so
// a single dependent chain uses a third of the unit; three chains fill it.
//
// The join rests on the CRC register being linear over GF(2): running register r over blocks A then B gives
// shift(r_A, |B|) ^ r0_B, where r_A is the register after A, r0_B the register of B alone started from zero,
// and shift(x, n) the register x after n zero bytes (x * x^(8n) mod P). That shift is itself linear in x, so
// it is four table lookups, one per byte of x.
struct ShiftOperator {
  std::array<Table, 4> bytes{};  // bytes[k][b] = shift(b << 8k, block bytes)
};

constexpr std::uint32_t shift_by_zeros(std::uint32_t crc, std::size_t zero_bytes) {
  for (std::size_t i = 0; i < zero_bytes; ++i) crc = (crc >> 8) ^ kTables[0][crc & 0xFFu];
  return crc;
}

constexpr ShiftOperator make_shift_operator(std::size_t block_bytes) {
  // The images of the 32 single-bit registers; every other register is an XOR of them.
  std::array<std::uint32_t, 32> bit_image{};
  for (int j = 0; j < 32; ++j) bit_image[j] = shift_by_zeros(std::uint32_t{1} << j, block_bytes);
  ShiftOperator op;
  for (int k = 0; k < 4; ++k) {
    for (std::uint32_t b = 0; b < 256; ++b) {
      std::uint32_t image = 0;
      for (int j = 0; j < 8; ++j) {
        if ((b >> j) & 1u) image ^= bit_image[8 * k + j];
      }
      op.bytes[k][b] = image;
    }
  }
  return op;
}

std::uint32_t apply(const ShiftOperator& op, std::uint32_t crc) {
  return op.bytes[0][crc & 0xFFu] ^ op.bytes[1][(crc >> 8) & 0xFFu] ^ op.bytes[2][(crc >> 16) & 0xFFu] ^
         op.bytes[3][crc >> 24];
}

std::uint64_t load_u64(const unsigned char* p) {
  std::uint64_t word;
  std::memcpy(&word, p, 8);
  return word;
}

// Block sizes of the three tiers, largest first: a buffer is eaten in groups of three blocks of the largest
// size that fits, then of the next, and the last bytes (under three of the smallest blocks) one chain only.
// The sizes suit the protocol's cycle frames (about 1.6 kB to 40 kB): each join costs about as much as 30
// serial bytes, so the smallest block keeps that overhead near a sixth.
constexpr std::size_t kLongBlock = 2048;
constexpr std::size_t kMediumBlock = 256;
constexpr std::size_t kShortBlock = 64;
constexpr ShiftOperator kShiftLong = make_shift_operator(kLongBlock);
constexpr ShiftOperator kShiftMedium = make_shift_operator(kMediumBlock);
constexpr ShiftOperator kShiftShort = make_shift_operator(kShortBlock);

template <std::size_t Block>
std::uint64_t three_streams(std::uint64_t crc, const unsigned char*& p, std::size_t& n, const ShiftOperator& shift) {
  static_assert(Block % 8 == 0);
  while (n >= 3 * Block) {
    std::uint64_t c0 = crc;
    std::uint64_t c1 = 0;
    std::uint64_t c2 = 0;
    for (std::size_t i = 0; i < Block; i += 8) {
      c0 = _mm_crc32_u64(c0, load_u64(p + i));
      c1 = _mm_crc32_u64(c1, load_u64(p + Block + i));
      c2 = _mm_crc32_u64(c2, load_u64(p + 2 * Block + i));
    }
    crc = apply(shift, static_cast<std::uint32_t>(c0)) ^ static_cast<std::uint32_t>(c1);
    crc = apply(shift, static_cast<std::uint32_t>(crc)) ^ static_cast<std::uint32_t>(c2);
    p += 3 * Block;
    n -= 3 * Block;
  }
  return crc;
}

#endif

}  // namespace

std::uint32_t crc32c_update(std::uint32_t state, std::span<const std::byte> data) {
  const auto* p = reinterpret_cast<const unsigned char*>(data.data());
  std::size_t n = data.size();
#if defined(__SSE4_2__)
  // The SSE4.2 crc32 instruction computes exactly CRC-32C; 8 bytes per instruction.
  std::uint64_t c = state;
  c = three_streams<kLongBlock>(c, p, n, kShiftLong);
  c = three_streams<kMediumBlock>(c, p, n, kShiftMedium);
  c = three_streams<kShortBlock>(c, p, n, kShiftShort);
  while (n >= 8) {
    c = _mm_crc32_u64(c, load_u64(p));
    p += 8;
    n -= 8;
  }
  std::uint32_t c32 = static_cast<std::uint32_t>(c);
  while (n > 0) {
    c32 = _mm_crc32_u8(c32, *p++);
    --n;
  }
  return c32;
#else
  std::uint32_t c = state;
  while (n >= 8) {
    const std::uint32_t lo = c ^ (std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 |
                                  std::uint32_t{p[3]} << 24);
    c = kTables[7][lo & 0xFF] ^ kTables[6][(lo >> 8) & 0xFF] ^ kTables[5][(lo >> 16) & 0xFF] ^
        kTables[4][lo >> 24] ^ kTables[3][p[4]] ^ kTables[2][p[5]] ^ kTables[1][p[6]] ^ kTables[0][p[7]];
    p += 8;
    n -= 8;
  }
  while (n > 0) {
    c = (c >> 8) ^ kTables[0][(c ^ *p++) & 0xFFu];
    --n;
  }
  return c;
#endif
}

}  // namespace demfdm::protocol
