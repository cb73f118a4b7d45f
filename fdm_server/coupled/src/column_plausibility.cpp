#include "demfdm/fdm_coupled/column_plausibility.hpp"

#include <algorithm>

#include "demfdm/fdm/cam_clay_k0_state.hpp"
#include "demfdm/unit_cell/cam_clay_undrained_strength.hpp"
#include "demfdm/unit_cell/hughes_withers_limit.hpp"
#include "demfdm/unit_cell/priebe_improvement.hpp"

namespace demfdm::fdm_coupled {
namespace {

// The clay's undrained strength at the initial vertical effective stress sigma_v (Pa); NaN for an elastic clay.
double undrained_strength(const fdm_config::ClaySettings& clay, double sigma_v, std::string& from) {
  const fdm_config::MaterialParameters& m = clay.material;
  switch (m.model) {
    case fdm::ConstitutiveModel::mohr_coulomb:
      from = "mohr_coulomb_cohesion";
      return m.mohr_coulomb.cohesion;
    case fdm::ConstitutiveModel::modified_cam_clay: {
      from = "mcc_triaxial_compression";
      if (!(sigma_v > 0.0)) return 0.0;  // no stress, no strength
      const fdm::CamClayProperties& p = m.cam_clay;
      // The K0 state of clay_settings.hpp: sigma'_xx = sigma'_zz = K0 sigma'_v; p_c of its largest past state.
      const double p0 = sigma_v * (1.0 + 2.0 * clay.k0) / 3.0;
      const double pc = fdm::cam_clay_k0_preconsolidation(p, sigma_v, m.cam_clay_state.overconsolidation_ratio);
      return cam_clay_undrained_strength(p.lambda, p.kappa, p.critical_state_ratio, p0, std::max(pc, p0))
          .undrained_strength;
    }
    case fdm::ConstitutiveModel::elastic: break;
  }
  return ColumnPlausibility::kNone;
}

}  // namespace

ColumnPlausibility column_plausibility(const fdm_config::UnitCellScene& scene, double bulging_depth) {
  ColumnPlausibility r;
  if (!scene.cell.has_column() || !scene.column.states_friction_angle()) return r;
  r.friction_angle_deg = scene.column.friction_angle_deg;
  r.area_ratio = scene.cell.area_ratio;
  const PriebeImprovement priebe = priebe_basic_improvement(r.area_ratio, r.friction_angle_deg);
  r.priebe_improvement_factor = priebe.improvement_factor;
  r.priebe_stress_concentration_ratio = priebe.stress_concentration_ratio;
  if (std::isnan(bulging_depth)) return r;
  const fdm_config::ClaySettings& clay = scene.clay;
  const double z = std::clamp(bulging_depth, 0.0, scene.cell.height);
  const double sigma_v = clay.consolidation_stress + (clay.density - clay.water_density) * clay.gravity * z;
  const double c_u = undrained_strength(clay, sigma_v, r.undrained_strength_from);
  if (std::isnan(c_u)) return r;
  r.hughes_withers_depth = z;
  r.hughes_withers_lateral_effective_stress = clay.k0 * sigma_v;
  r.hughes_withers_undrained_strength = c_u;
  r.hughes_withers_limit_stress =
      hughes_withers_limit(r.friction_angle_deg, r.hughes_withers_lateral_effective_stress, c_u).limit_vertical_stress;
  return r;
}

const char* column_plausibility_description() {
  return "closed-form plausibility band for the stated column friction angle (not exact for this cell): Priebe "
         "(1995) basic improvement factor n0 and the stress concentration ratio it implies, (n0 - (1 - a_s)) / a_s, "
         "at the cell's area replacement ratio; Hughes & Withers (1974) limit vertical stress of a bulging column, "
         "K_p (sigma'_r0 + 4 c_u), an AXISYMMETRIC cavity-expansion formula (this cell is plane strain), with "
         "sigma'_r0 = K0 sigma'_v0 of the clay at the depth of the largest measured bulging and c_u the clay's "
         "(Mohr-Coulomb cohesion, or Modified Cam Clay's triaxial-compression undrained strength of its K0 state)";
}

}  // namespace demfdm::fdm_coupled
