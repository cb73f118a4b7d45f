#include "demfdm/unit_cell/priebe_improvement.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace demfdm {

PriebeImprovement priebe_basic_improvement(double area_ratio, double friction_angle_deg) {
  if (!(area_ratio > 0.0 && area_ratio < 1.0)) {
    throw std::invalid_argument(fmt::format("Priebe: area replacement ratio {} not allowed; need 0 < a_s < 1", area_ratio));
  }
  if (!(friction_angle_deg > 0.0 && friction_angle_deg < 90.0)) {
    throw std::invalid_argument(
        fmt::format("Priebe: column friction angle {} deg not allowed; need 0 < phi_c < 90 deg", friction_angle_deg));
  }
  const double a = area_ratio;
  const double t = std::tan((45.0 - 0.5 * friction_angle_deg) * std::numbers::pi / 180.0);
  PriebeImprovement p;
  p.active_earth_pressure_coefficient = t * t;
  p.improvement_factor = 1.0 + a * ((5.0 - a) / (4.0 * p.active_earth_pressure_coefficient * (1.0 - a)) - 1.0);
  p.stress_concentration_ratio = (p.improvement_factor - (1.0 - a)) / a;
  return p;
}

}  // namespace demfdm
