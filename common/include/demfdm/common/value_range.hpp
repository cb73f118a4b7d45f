#pragma once
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>

#include <fmt/format.h>

namespace demfdm {

// The set of values a scenario getter accepts, as an interval whose two ends are each unbounded, closed
// (value may equal the bound) or open (value must differ from it). describe() gives the text used in error
// messages, e.g. "0 <= value < 1", "value > 0", "any number".
template <typename T>
class ValueRange {
 public:
  enum class End { kUnbounded, kClosed, kOpen };

  static ValueRange any() { return {}; }
  static ValueRange closed(T lower, T upper) { return {lower, End::kClosed, upper, End::kClosed}; }  // lo <= v <= hi
  static ValueRange open(T lower, T upper) { return {lower, End::kOpen, upper, End::kOpen}; }        // lo < v < hi
  static ValueRange closed_open(T lower, T upper) { return {lower, End::kClosed, upper, End::kOpen}; }  // lo <= v < hi
  static ValueRange open_closed(T lower, T upper) { return {lower, End::kOpen, upper, End::kClosed}; }  // lo < v <= hi
  static ValueRange positive() { return {T{0}, End::kOpen, T{0}, End::kUnbounded}; }                   // v > 0
  static ValueRange non_negative() { return {T{0}, End::kClosed, T{0}, End::kUnbounded}; }             // v >= 0
  static ValueRange at_least(T lower) { return {lower, End::kClosed, T{0}, End::kUnbounded}; }          // v >= lo
  static ValueRange greater_than(T lower) { return {lower, End::kOpen, T{0}, End::kUnbounded}; }        // v > lo
  static ValueRange at_most(T upper) { return {T{0}, End::kUnbounded, upper, End::kClosed}; }           // v <= hi
  static ValueRange less_than(T upper) { return {T{0}, End::kUnbounded, upper, End::kOpen}; }           // v < hi

  // NaN is in no range; infinities fail every bounded end (and the scenario getters reject them anyway).
  bool contains(T value) const {
    if constexpr (std::is_floating_point_v<T>) {
      if (std::isnan(value)) return false;
    }
    if (lower_end_ == End::kClosed && !(value >= lower_)) return false;
    if (lower_end_ == End::kOpen && !(value > lower_)) return false;
    if (upper_end_ == End::kClosed && !(value <= upper_)) return false;
    if (upper_end_ == End::kOpen && !(value < upper_)) return false;
    return true;
  }

  std::string describe() const {
    const bool has_lower = lower_end_ != End::kUnbounded;
    const bool has_upper = upper_end_ != End::kUnbounded;
    if (!has_lower && !has_upper) return std::is_floating_point_v<T> ? "any number" : "any integer";
    std::string text;
    if (has_lower) text += fmt::format("{} {} ", lower_, lower_end_ == End::kClosed ? "<=" : "<");
    text += "value";
    if (has_upper) text += fmt::format(" {} {}", upper_end_ == End::kClosed ? "<=" : "<", upper_);
    if (has_lower && !has_upper) text = fmt::format("value {} {}", lower_end_ == End::kClosed ? ">=" : ">", lower_);
    return text;
  }

 private:
  ValueRange() = default;
  ValueRange(T lower, End lower_end, T upper, End upper_end)
      : lower_(lower), upper_(upper), lower_end_(lower_end), upper_end_(upper_end) {}

  T lower_{};
  T upper_{};
  End lower_end_ = End::kUnbounded;
  End upper_end_ = End::kUnbounded;
};

using RealRange = ValueRange<double>;
using IntegerRange = ValueRange<std::int64_t>;

}  // namespace demfdm
