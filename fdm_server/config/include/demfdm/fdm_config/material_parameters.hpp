#pragma once
#include <optional>
#include <string_view>

#include "demfdm/common/scenario_table.hpp"
#include "demfdm/fdm/materials.hpp"

namespace demfdm::fdm_config {

// The initial state of a Modified Cam Clay material, set once the initial stresses are (set_cam_clay_state,
// initial_stress.hpp): p_c from the overconsolidation ratio, v from the void ratio or the NCL's N.
struct CamClayInitialState {
  double overconsolidation_ratio = 1.0;
  double nc_line_volume = 0.0;      // N, v on the normal compression line at p' = 1 kPa; 0: use the void ratio
  double initial_void_ratio = 0.0;  // e0; used when nc_line_volume = 0
};

// One material as a scene gives it: the model and that model's parameters, read by the same keys in a
// standalone scene ([[fdm.materials]]) and in a coupled unit-cell scene ([clay.<model>]).
struct MaterialParameters {
  fdm::ConstitutiveModel model = fdm::ConstitutiveModel::mohr_coulomb;
  fdm::ElasticProperties elastic;           // model == elastic
  fdm::MohrCoulombProperties mohr_coulomb;  // model == mohr_coulomb
  fdm::CamClayProperties cam_clay;          // model == modified_cam_clay
  CamClayInitialState cam_clay_state;       // model == modified_cam_clay
  double pore_fluid_stiffness = 0.0;        // K_w / n (Pa); 0: drained
};

// The name a scene gives a model by: "elastic", "mohr_coulomb", "mcc" (also the name of a coupled scene's
// parameter table, [clay.mcc]).
std::string_view material_model_name(fdm::ConstitutiveModel model);
// The string key `key` of `table` as a model name (`default_model` when absent; required without one). The
// spelling of earlier versions ("modified_cam_clay") is refused with a did-you-mean naming the accepted one.
fdm::ConstitutiveModel read_material_model(const ScenarioTable& table, std::string_view key,
                                           std::optional<fdm::ConstitutiveModel> default_model);

// Reads the parameters of `model` from `table`. The keys, one set for every scene kind:
//   elastic, mohr_coulomb: the elastic moduli as either young and poisson or bulk_modulus and shear_modulus
//   mohr_coulomb:          cohesion, friction_angle (degrees), dilation_angle (0), tension_limit (0)
//   mcc:                   lambda, kappa, critical_state_ratio, poisson, minimum_mean_stress (1 Pa), ocr (1),
//                          initial_void_ratio or nc_line_volume
//   every model:           pore_fluid_stiffness (0: drained)
// The other spellings of earlier versions (poisson_ratio, overconsolidation_ratio, pore_stiffness) are refused
// with a did-you-mean naming the accepted key. Errors are ScenarioError naming file, key, value and range.
MaterialParameters read_material_parameters(const ScenarioTable& table, fdm::ConstitutiveModel model);

}  // namespace demfdm::fdm_config
