#include "demfdm/unit_cell/cam_clay_undrained_strength.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace demfdm {

CamClayUndrainedStrength cam_clay_undrained_strength(double lambda, double kappa, double critical_state_ratio,
                                                     double mean_effective_stress, double preconsolidation_stress) {
  if (!(kappa > 0.0 && kappa < lambda) || !std::isfinite(lambda) || !(critical_state_ratio > 0.0) ||
      !std::isfinite(critical_state_ratio)) {
    throw std::invalid_argument(fmt::format("Cam clay c_u: lambda = {}, kappa = {}, M = {} not allowed; need "
                                            "0 < kappa < lambda and M > 0", lambda, kappa, critical_state_ratio));
  }
  if (!(mean_effective_stress > 0.0) || !(preconsolidation_stress >= mean_effective_stress) ||
      !std::isfinite(preconsolidation_stress)) {
    throw std::invalid_argument(fmt::format("Cam clay c_u: p'0 = {} Pa, p'c = {} Pa not allowed; need 0 < p'0 <= p'c",
                                            mean_effective_stress, preconsolidation_stress));
  }
  CamClayUndrainedStrength s;
  s.plastic_volumetric_ratio = (lambda - kappa) / lambda;
  s.failure_mean_stress =
      mean_effective_stress * std::pow(preconsolidation_stress / (2.0 * mean_effective_stress), s.plastic_volumetric_ratio);
  s.undrained_strength = 0.5 * critical_state_ratio * s.failure_mean_stress;
  return s;
}

}  // namespace demfdm
