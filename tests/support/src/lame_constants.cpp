#include "demfdm/test_support/lame_constants.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace demfdm {

namespace {

void check_young_poisson(double youngs_modulus, double poisson_ratio) {
  if (!std::isfinite(youngs_modulus) || !(youngs_modulus > 0.0) || !std::isfinite(poisson_ratio) ||
      !(poisson_ratio > -1.0) || !(poisson_ratio < 0.5)) {
    throw std::invalid_argument(fmt::format(
        "elastic constants E = {} and nu = {} are not allowed; need E > 0 and -1 < nu < 0.5", youngs_modulus,
        poisson_ratio));
  }
}

}  // namespace

double lame_lambda(double youngs_modulus, double poisson_ratio) {
  check_young_poisson(youngs_modulus, poisson_ratio);
  return youngs_modulus * poisson_ratio / ((1.0 + poisson_ratio) * (1.0 - 2.0 * poisson_ratio));
}

double lame_shear_modulus(double youngs_modulus, double poisson_ratio) {
  check_young_poisson(youngs_modulus, poisson_ratio);
  return youngs_modulus / (2.0 * (1.0 + poisson_ratio));
}

}  // namespace demfdm
