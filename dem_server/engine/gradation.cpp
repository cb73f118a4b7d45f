#include "demfdm/dem/gradation.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace demfdm::dem {

void validate(const Gradation& g) {
  if (g.sieve.empty()) {
    if (!(g.min_radius > 0.0) || !(g.max_radius >= g.min_radius) || !std::isfinite(g.max_radius)) {
      throw std::invalid_argument(fmt::format(
          "gradation: need 0 < min_radius <= max_radius (finite), got min_radius = {}, max_radius = {}",
          g.min_radius, g.max_radius));
    }
    return;
  }
  if (g.sieve.size() < 2) throw std::invalid_argument("gradation: a sieve curve needs at least two points");
  for (std::size_t k = 0; k < g.sieve.size(); ++k) {
    const auto [d, p] = g.sieve[k];
    if (!(d > 0.0) || !std::isfinite(d)) {
      throw std::invalid_argument(fmt::format("gradation: sieve point {} has size {}, must be > 0", k, d));
    }
    if (!(p >= 0.0 && p <= 100.0)) {
      throw std::invalid_argument(fmt::format("gradation: sieve point {} has percent passing {}, allowed 0..100", k, p));
    }
    if (k > 0 && !(d > g.sieve[k - 1].first)) {
      throw std::invalid_argument(fmt::format("gradation: sieve sizes must increase (point {}: {} after {})", k, d,
                                              g.sieve[k - 1].first));
    }
    if (k > 0 && p < g.sieve[k - 1].second) {
      throw std::invalid_argument(fmt::format("gradation: percent passing must not decrease (point {}: {} after {})",
                                              k, p, g.sieve[k - 1].second));
    }
  }
  if (g.sieve.front().second != 0.0 || g.sieve.back().second != 100.0) {
    throw std::invalid_argument(fmt::format("gradation: the sieve curve must start at 0 % and end at 100 % passing "
                                            "(got {} and {})", g.sieve.front().second, g.sieve.back().second));
  }
}

double smallest_radius(const Gradation& g) {
  if (g.sieve.empty()) return g.min_radius;
  for (std::size_t k = 1; k < g.sieve.size(); ++k) {
    if (g.sieve[k].second > g.sieve[k - 1].second) return 0.5 * g.sieve[k - 1].first;
  }
  return 0.5 * g.sieve.front().first;
}

double largest_radius(const Gradation& g) {
  if (g.sieve.empty()) return g.max_radius;
  for (std::size_t k = g.sieve.size() - 1; k > 0; --k) {
    if (g.sieve[k].second > g.sieve[k - 1].second) return 0.5 * g.sieve[k].first;
  }
  return 0.5 * g.sieve.back().first;
}

double sample_radius(const Gradation& g, RandomStream& random) {
  if (g.sieve.empty()) return random.uniform(g.min_radius, g.max_radius);
  // Number weight of each bin: mass fraction / mean d^2 in the bin.
  double total = 0.0;
  const std::size_t bins = g.sieve.size() - 1;
  double weights[64];
  std::vector<double> many;
  double* w = weights;
  if (bins > 64) {
    many.resize(bins);
    w = many.data();
  }
  for (std::size_t k = 0; k < bins; ++k) {
    const double a = g.sieve[k].first, b = g.sieve[k + 1].first;
    const double mass_fraction = (g.sieve[k + 1].second - g.sieve[k].second) / 100.0;
    w[k] = mass_fraction / ((a * a + a * b + b * b) / 3.0);
    total += w[k];
  }
  double pick = random.uniform() * total;
  std::size_t bin = 0;
  for (; bin + 1 < bins; ++bin) {
    if (pick < w[bin]) break;
    pick -= w[bin];
  }
  while (w[bin] == 0.0 && bin > 0) --bin;  // rounding fell into an empty tail bin
  const double d = random.uniform(g.sieve[bin].first, g.sieve[bin + 1].first);
  return 0.5 * d;
}

}  // namespace demfdm::dem
