#pragma once
#include <cmath>
#include <limits>
#include <string>

#include "demfdm/fdm_config/unit_cell_scene.hpp"

namespace demfdm::fdm_coupled {

// The closed-form plausibility band of a unit cell's column (issue 12 item 6; project VERIFICATION.md), from
// the column's friction angle as the scene states it (column_settings.hpp) and the clay's initial state:
// - Priebe's (1995) basic improvement factor n0 and the stress concentration ratio it implies, at the cell's
//   area replacement ratio (priebe_improvement.hpp);
// - Hughes & Withers' (1974) limit vertical stress of the column bulging into the clay, K_p (sigma'_r0 + 4 c_u)
//   (hughes_withers_limit.hpp): an AXISYMMETRIC cavity-expansion formula, a band beside the plane-strain cell's
//   computed limit, not its answer. sigma'_r0 = K0 sigma'_v0(z), sigma'_v0(z) = clay.consolidation_stress +
//   gamma' z, at the depth z of the largest bulging the run measured; c_u the clay's cohesion when it is
//   Mohr-Coulomb, the triaxial-compression undrained strength of its K0 state when it is Modified Cam Clay
//   (cam_clay_undrained_strength.hpp), none for an elastic clay.
// Every figure is NaN when it cannot be formed: no stated angle or no column (the whole band), no measured
// bulging depth or an elastic clay (Hughes & Withers').
struct ColumnPlausibility {
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  double friction_angle_deg = kNone;
  double area_ratio = kNone;
  double priebe_improvement_factor = kNone;
  double priebe_stress_concentration_ratio = kNone;
  double hughes_withers_depth = kNone;                    // m below the surface
  double hughes_withers_lateral_effective_stress = kNone;  // sigma'_r0 (Pa)
  double hughes_withers_undrained_strength = kNone;       // c_u (Pa)
  double hughes_withers_limit_stress = kNone;             // sigma'_v,lim (Pa)
  std::string undrained_strength_from;                    // "mohr_coulomb_cohesion", "mcc_triaxial_compression"
  bool has_band() const { return !std::isnan(priebe_improvement_factor); }
  bool has_hughes_withers() const { return !std::isnan(hughes_withers_limit_stress); }
};

// `bulging_depth`: m below the surface where the column bulges most (NaN: not measured).
ColumnPlausibility column_plausibility(const fdm_config::UnitCellScene& scene, double bulging_depth);

// One sentence for the results: what the band is and that Hughes & Withers' is axisymmetric.
const char* column_plausibility_description();

}  // namespace demfdm::fdm_coupled
