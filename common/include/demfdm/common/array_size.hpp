#pragma once
#include <cstddef>
#include <limits>
#include <string>

#include <fmt/format.h>

namespace demfdm {

// Allowed element counts of a scenario array, e.g. exactly 2 for a 2D vector.
struct ArraySize {
  std::size_t min = 0;
  std::size_t max = std::numeric_limits<std::size_t>::max();
  static ArraySize any() { return {}; }
  static ArraySize exactly(std::size_t n) { return {n, n}; }
  static ArraySize at_least(std::size_t n) { return {n, std::numeric_limits<std::size_t>::max()}; }
  static ArraySize between(std::size_t lo, std::size_t hi) { return {lo, hi}; }
  bool contains(std::size_t n) const { return n >= min && n <= max; }
  std::string describe() const {
    if (min == max) return fmt::format("exactly {} element{}", min, min == 1 ? "" : "s");
    if (max == std::numeric_limits<std::size_t>::max()) return fmt::format("at least {} elements", min);
    return fmt::format("{} to {} elements", min, max);
  }
};

}  // namespace demfdm
