#include "demfdm/unit_cell/hughes_withers_limit.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace demfdm {

HughesWithersLimit hughes_withers_limit(double friction_angle_deg, double lateral_effective_stress,
                                        double undrained_strength) {
  if (!(friction_angle_deg > 0.0 && friction_angle_deg < 90.0)) {
    throw std::invalid_argument(fmt::format(
        "Hughes & Withers: column friction angle {} deg not allowed; need 0 < phi_c < 90 deg", friction_angle_deg));
  }
  if (!(lateral_effective_stress >= 0.0) || !std::isfinite(lateral_effective_stress) || !(undrained_strength >= 0.0) ||
      !std::isfinite(undrained_strength)) {
    throw std::invalid_argument(fmt::format("Hughes & Withers: sigma'_r0 = {} Pa, c_u = {} Pa not allowed; need "
                                            "finite values >= 0", lateral_effective_stress, undrained_strength));
  }
  const double s = std::sin(friction_angle_deg * std::numbers::pi / 180.0);
  HughesWithersLimit h;
  h.passive_earth_pressure_coefficient = (1.0 + s) / (1.0 - s);
  h.limit_radial_stress = lateral_effective_stress + 4.0 * undrained_strength;
  h.limit_vertical_stress = h.passive_earth_pressure_coefficient * h.limit_radial_stress;
  return h;
}

}  // namespace demfdm
