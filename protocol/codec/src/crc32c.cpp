#include "demfdm/protocol/crc32c.hpp"

#include <array>
#include <cstring>

#if defined(__SSE4_2__)
#include <nmmintrin.h>
#endif
#if defined(__SSE4_2__) && defined(__PCLMUL__) && defined(__AVX512F__) && defined(__VPCLMULQDQ__)
#include <immintrin.h>
#define DEMFDM_CRC32C_FOLDING 1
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

#if defined(DEMFDM_CRC32C_FOLDING)

// Folding with carry-less multiplication (Gopal et al., "Fast CRC Computation for Generic Polynomials Using
// PCLMULQDQ Instruction", Intel 2009), four 128-bit lanes per AVX-512 register. A 128-bit chunk X of the
// message stands for X(x) * x^(bits after it); moving it forward by D bits is a multiplication by x^D, done
// on its two 64-bit halves with 33-bit constants K(D + 32) (first half, higher degree in the reflected
// order) and K(D - 32) (second half), where K(n) = reflect32(x^n mod P) << 1 (the shift absorbs the one-bit
// offset of a carry-less product of reflected operands). Checked against the paper's gzip constants
// (K(480) = 0x1c6e41596, K(544) = 0x154442bd4 for D = 512). The result is only congruent modulo P, so the
// last 128-bit chunk left after folding is reduced by the crc32 instruction itself, which is exact.
constexpr std::uint32_t kPolynomialNormal = 0x1EDC6F41u;  // the Castagnoli polynomial, x^32 implied

constexpr std::uint64_t fold_constant(unsigned n) {
  std::uint32_t r = 1;  // x^n mod P by repeated multiplication by x
  for (unsigned i = 0; i < n; ++i) r = (r & 0x80000000u) ? (r << 1) ^ kPolynomialNormal : r << 1;
  std::uint32_t reflected = 0;
  for (int i = 0; i < 32; ++i) reflected |= ((r >> i) & 1u) << (31 - i);
  return std::uint64_t{reflected} << 1;
}

// Constants for moving a 128-bit lane forward by `Bits`, evaluated at compile time: the first half's in the
// low 64 bits. (All four lanes spelled out, and lanes taken apart through memory below, because GCC 12's
// _mm512_broadcast_i32x4 and lane extracts start from an undefined register and trip -Wmaybe-uninitialized.)
template <unsigned Bits>
struct FoldConstants {
  static constexpr auto first = static_cast<long long>(fold_constant(Bits + 32));
  static constexpr auto second = static_cast<long long>(fold_constant(Bits - 32));
  static __m128i x1() { return _mm_set_epi64x(second, first); }
  static __m512i x4() { return _mm512_set_epi64(second, first, second, first, second, first, second, first); }
};

// x moved forward by the constants' distance, plus the data that lies there.
__m512i fold(__m512i x, __m512i k, __m512i data) {
  return _mm512_ternarylogic_epi64(_mm512_clmulepi64_epi128(x, k, 0x00), _mm512_clmulepi64_epi128(x, k, 0x11),
                                   data, 0x96);  // three-way XOR
}
__m128i fold(__m128i x, __m128i k, __m128i data) {
  return _mm_xor_si128(_mm_xor_si128(_mm_clmulepi64_si128(x, k, 0x00), _mm_clmulepi64_si128(x, k, 0x11)), data);
}

constexpr std::size_t kFoldMinimum = 256;

// Consumes all whole 16-byte chunks of a buffer of at least kFoldMinimum bytes; returns the CRC register
// after them, so the caller finishes the last bytes (under 16) one by one.
std::uint32_t fold_chunks(std::uint32_t crc, const unsigned char*& p, std::size_t& n) {
  const __m512i k2048 = FoldConstants<2048>::x4();
  const __m512i k512 = FoldConstants<512>::x4();
  const __m128i k128 = FoldConstants<128>::x1();
  // The running register enters as an XOR into the first four bytes (what the crc32 instruction would do).
  const __m512i initial = _mm512_set_epi32(0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, static_cast<int>(crc));
  __m512i x0 = _mm512_xor_si512(_mm512_loadu_si512(p), initial);
  __m512i x1 = _mm512_loadu_si512(p + 64);
  __m512i x2 = _mm512_loadu_si512(p + 128);
  __m512i x3 = _mm512_loadu_si512(p + 192);
  p += 256;
  n -= 256;
  while (n >= 256) {  // four independent registers hide the multiplier's latency
    x0 = fold(x0, k2048, _mm512_loadu_si512(p));
    x1 = fold(x1, k2048, _mm512_loadu_si512(p + 64));
    x2 = fold(x2, k2048, _mm512_loadu_si512(p + 128));
    x3 = fold(x3, k2048, _mm512_loadu_si512(p + 192));
    p += 256;
    n -= 256;
  }
  __m512i x = fold(fold(fold(x0, k512, x1), k512, x2), k512, x3);
  while (n >= 64) {
    x = fold(x, k512, _mm512_loadu_si512(p));
    p += 64;
    n -= 64;
  }
  alignas(64) __m128i lanes[4];
  _mm512_store_si512(lanes, x);
  __m128i a = lanes[0];
  a = fold(a, k128, lanes[1]);
  a = fold(a, k128, lanes[2]);
  a = fold(a, k128, lanes[3]);
  while (n >= 16) {
    a = fold(a, k128, _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
    p += 16;
    n -= 16;
  }
  const std::uint64_t c = _mm_crc32_u64(0, static_cast<std::uint64_t>(_mm_cvtsi128_si64(a)));
  return static_cast<std::uint32_t>(_mm_crc32_u64(c, static_cast<std::uint64_t>(_mm_extract_epi64(a, 1))));
}

#endif

}  // namespace

namespace detail {

// crc32c_update with or without the folding stage, so that a test can check the stages below it on a host
// that has folding too. Not in the public header: crc32c_update is the interface.
std::uint32_t crc32c_update_stages(std::uint32_t state, std::span<const std::byte> data, bool allow_folding) {
  const auto* p = reinterpret_cast<const unsigned char*>(data.data());
  std::size_t n = data.size();
#if defined(__SSE4_2__)
  // The SSE4.2 crc32 instruction computes exactly CRC-32C; 8 bytes per instruction.
  std::uint64_t c = state;
#if defined(DEMFDM_CRC32C_FOLDING)
  if (allow_folding && n >= kFoldMinimum) c = fold_chunks(state, p, n);
#else
  (void)allow_folding;
#endif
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
  (void)allow_folding;
  while (n > 0) {
    c = (c >> 8) ^ kTables[0][(c ^ *p++) & 0xFFu];
    --n;
  }
  return c;
#endif
}

}  // namespace detail

std::uint32_t crc32c_update(std::uint32_t state, std::span<const std::byte> data) {
  return detail::crc32c_update_stages(state, data, true);
}

}  // namespace demfdm::protocol
