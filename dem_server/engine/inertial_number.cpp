#include "demfdm/dem/inertial_number.hpp"

#include <cmath>
#include <stdexcept>

namespace demfdm::dem {

double inertial_number(double strain_rate, double diameter, double grain_density, double pressure) {
  if (!(diameter >= 0.0) || !(grain_density >= 0.0) || !std::isfinite(strain_rate)) {
    throw std::invalid_argument("inertial_number: needs a finite strain rate, diameter >= 0 and density >= 0");
  }
  if (!(pressure > 0.0)) return 0.0;
  return std::abs(strain_rate) * diameter * std::sqrt(grain_density / pressure);
}

}  // namespace demfdm::dem
