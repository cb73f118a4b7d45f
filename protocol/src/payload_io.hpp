#pragma once
// Internal to the codec: cursor-style writer and bounds-checked reader of payload fields (SPEC.md section 2).
#include <fmt/format.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "demfdm/protocol/byte_order.hpp"
#include "demfdm/protocol/protocol_error.hpp"

namespace demfdm::protocol::detail {

// Writes into a buffer already sized to the exact payload length (the encoders compute it first, so the hot
// path is one resize and straight stores).
class PayloadWriter {
 public:
  explicit PayloadWriter(std::byte* begin) : p_(begin) {}
  template <typename T>
  void put(T v) {
    store_le<T>(p_, v);
    p_ += sizeof(T);
  }
  void put_string(std::string_view s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size()));
    for (char c : s) *p_++ = static_cast<std::byte>(c);
  }
  void put_zeros(std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) *p_++ = std::byte{0};
  }
  std::byte* position() const { return p_; }

 private:
  std::byte* p_;
};

class PayloadReader {
 public:
  PayloadReader(std::span<const std::byte> payload, std::uint64_t cycle) : data_(payload), cycle_(cycle) {}

  std::size_t remaining() const { return data_.size() - pos_; }

  void need(std::size_t n, std::string_view what) const {
    if (remaining() < n) {
      throw ProtocolError(ErrorCode::kTruncated,
                          fmt::format("payload truncated reading {}: {} bytes needed, {} left", what, n, remaining()),
                          cycle_);
    }
  }
  template <typename T>
  T get(std::string_view what) {
    need(sizeof(T), what);
    T v = load_le<T>(data_.data() + pos_);
    pos_ += sizeof(T);
    return v;
  }
  // Unchecked read after a `need` that covered it (array loops).
  template <typename T>
  T get_unchecked() {
    T v = load_le<T>(data_.data() + pos_);
    pos_ += sizeof(T);
    return v;
  }
  double get_finite(std::string_view what) {
    const double v = get<double>(what);
    check_finite(v, what);
    return v;
  }
  void check_finite(double v, std::string_view what, std::size_t index = ~std::size_t{0}) const {
    if (!std::isfinite(v)) {
      if (index == ~std::size_t{0}) {
        throw ProtocolError(ErrorCode::kNonFinite, fmt::format("non-finite value {} in field {}", v, what), cycle_);
      }
      throw ProtocolError(ErrorCode::kNonFinite, fmt::format("non-finite value {} in field {}[{}]", v, what, index),
                          cycle_);
    }
  }
  void expect_zero(std::size_t n, std::string_view what) {
    need(n, what);
    for (std::size_t i = 0; i < n; ++i) {
      if (data_[pos_ + i] != std::byte{0}) {
        throw ProtocolError(ErrorCode::kMalformed, fmt::format("reserved bytes of {} are not zero", what), cycle_);
      }
    }
    pos_ += n;
  }
  // A u32 count, checked against its limit and against the bytes left for `record_bytes` per element,
  // before any allocation.
  std::uint32_t get_count(std::string_view what, std::uint32_t limit, std::size_t record_bytes) {
    const auto n = get<std::uint32_t>(what);
    if (n > limit) {
      throw ProtocolError(ErrorCode::kMalformed, fmt::format("{} {} exceeds the limit of {}", what, n, limit), cycle_);
    }
    need(std::size_t{n} * record_bytes, what);
    return n;
  }
  std::string get_string(std::string_view what, std::uint32_t limit) {
    const auto n = get<std::uint32_t>(what);
    if (n > limit) {
      throw ProtocolError(ErrorCode::kMalformed,
                          fmt::format("string {} of {} bytes exceeds the limit of {}", what, n, limit), cycle_);
    }
    need(n, what);
    std::string s(reinterpret_cast<const char*>(data_.data() + pos_), n);
    pos_ += n;
    return s;
  }
  std::uint64_t cycle() const { return cycle_; }

 private:
  std::span<const std::byte> data_;
  std::size_t pos_ = 0;
  std::uint64_t cycle_;
};

}  // namespace demfdm::protocol::detail
