// CRC-32C against a bit-at-a-time reference written straight from the definition (RFC 3720 B.4), over every
// length the fast path splits differently: the three-stream tiers, their joins and the serial tail.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "demfdm/protocol/crc32c.hpp"

using namespace demfdm::protocol;

namespace demfdm::protocol::detail {
// Internal entry of protocol/codec/src/crc32c.cpp: the same CRC with the carry-less folding stage switched off, so
// the crc32-instruction stages (three streams, then serial) are checked on every length here even on a host
// whose crc32c_update folds everything from 256 bytes on.
std::uint32_t crc32c_update_stages(std::uint32_t state, std::span<const std::byte> data, bool allow_folding);
}  // namespace demfdm::protocol::detail

namespace {

std::uint32_t reference_crc32c(const std::byte* data, std::size_t n) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= static_cast<std::uint32_t>(data[i]);
    for (int bit = 0; bit < 8; ++bit) crc = (crc & 1u) ? (crc >> 1) ^ 0x82F63B78u : crc >> 1;
  }
  return crc ^ 0xFFFFFFFFu;
}

// Bytes from a 64-bit linear congruential generator (Knuth's MMIX constants): reproducible, no zero runs.
std::vector<std::byte> pseudo_random_bytes(std::size_t n) {
  std::vector<std::byte> out(n);
  std::uint64_t x = 0x9E3779B97F4A7C15u;
  for (auto& b : out) {
    x = x * 6364136223846793005u + 1442695040888963407u;
    b = static_cast<std::byte>(x >> 56);
  }
  return out;
}

}  // namespace

TEST(ProtocolCrc32cFast, CheckValueOfRfc3720) {
  const char* text = "123456789";
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(text), std::strlen(text));
  EXPECT_EQ(crc32c(bytes), 0xE3069283u);
  EXPECT_EQ(reference_crc32c(bytes.data(), bytes.size()), 0xE3069283u);
}

TEST(ProtocolCrc32cFast, EveryLengthUpTo4096MatchesTheBytewiseReference) {
  const auto data = pseudo_random_bytes(4096);
  for (std::size_t n = 0; n <= data.size(); ++n) {
    ASSERT_EQ(crc32c(std::span(data).first(n)), reference_crc32c(data.data(), n)) << "length " << n;
  }
}

TEST(ProtocolCrc32cFast, StagesWithoutFoldingMatchTheBytewiseReference) {
  const auto data = pseudo_random_bytes(40000);
  auto without_folding = [&](std::size_t offset, std::size_t n) {
    return crc32c_end(detail::crc32c_update_stages(crc32c_begin(), std::span(data).subspan(offset, n), false));
  };
  for (std::size_t n = 0; n <= 4096; ++n) {
    ASSERT_EQ(without_folding(0, n), reference_crc32c(data.data(), n)) << "length " << n;
  }
  for (std::size_t n : {std::size_t{6143}, std::size_t{6144}, std::size_t{6456}, std::size_t{9664},
                        std::size_t{25656}, std::size_t{38464}}) {
    ASSERT_EQ(without_folding(5, n), reference_crc32c(data.data() + 5, n)) << "length " << n;
  }
}

TEST(ProtocolCrc32cFast, UnalignedStartsMatchTheBytewiseReference) {
  const auto data = pseudo_random_bytes(4096 + 16);
  for (std::size_t offset = 1; offset < 16; ++offset) {
    for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{191}, std::size_t{192},
                          std::size_t{200}, std::size_t{767}, std::size_t{768}, std::size_t{1000}, std::size_t{4096}}) {
      ASSERT_EQ(crc32c(std::span(data).subspan(offset, n)), reference_crc32c(data.data() + offset, n))
          << "offset " << offset << " length " << n;
    }
  }
}

// Lengths around the largest tier (three blocks of 2048 bytes) and several of its groups, as cycle frames of
// 400 to 1600 interface nodes have them.
TEST(ProtocolCrc32cFast, LongBuffersMatchTheBytewiseReference) {
  const auto data = pseudo_random_bytes(40000);
  for (std::size_t n : {std::size_t{6143}, std::size_t{6144}, std::size_t{6145}, std::size_t{6456},
                        std::size_t{9664}, std::size_t{12288}, std::size_t{25656}, std::size_t{38464},
                        std::size_t{39999}}) {
    for (std::size_t offset : {std::size_t{0}, std::size_t{3}}) {
      if (offset + n > data.size()) continue;
      ASSERT_EQ(crc32c(std::span(data).subspan(offset, n)), reference_crc32c(data.data() + offset, n))
          << "offset " << offset << " length " << n;
    }
  }
}

// Continuing a running CRC across any split point gives the one-shot value (the receiver sums a frame in
// three pieces: header up to the checksum, four zero bytes, the rest).
TEST(ProtocolCrc32cFast, SplitUpdatesEqualOneShot) {
  const auto data = pseudo_random_bytes(7000);
  const std::uint32_t whole = crc32c(data);
  for (std::size_t cut : {std::size_t{0}, std::size_t{1}, std::size_t{24}, std::size_t{193}, std::size_t{2048},
                          std::size_t{6143}, std::size_t{7000}}) {
    std::uint32_t s = crc32c_begin();
    s = crc32c_update(s, std::span(data).first(cut));
    s = crc32c_update(s, std::span(data).subspan(cut));
    EXPECT_EQ(crc32c_end(s), whole) << "cut at " << cut;
  }
}
