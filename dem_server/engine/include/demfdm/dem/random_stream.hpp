#pragma once
#include <cstdint>
#include <random>

namespace demfdm::dem {

// Seeded random numbers with explicitly coded distributions: std::mt19937_64's sequence is fixed by the standard,
// the std:: distributions are not, so they would make generated assemblies differ between library versions.
class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1): the top 53 bits of one 64-bit draw.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  std::mt19937_64& engine() { return engine_; }
  const std::mt19937_64& engine() const { return engine_; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace demfdm::dem
