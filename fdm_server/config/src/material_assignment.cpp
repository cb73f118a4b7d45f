#include "demfdm/fdm_config/material_assignment.hpp"

#include "demfdm/fdm/initial_stress.hpp"

namespace demfdm::fdm_config {

void assign_material(fdm::FdmModel& model, const std::vector<std::int32_t>& zones, const MaterialParameters& material,
                     double density) {
  switch (material.model) {
    case fdm::ConstitutiveModel::elastic: fdm::assign_elastic(model, zones, material.elastic, density); break;
    case fdm::ConstitutiveModel::mohr_coulomb: fdm::assign_mohr_coulomb(model, zones, material.mohr_coulomb, density); break;
    case fdm::ConstitutiveModel::modified_cam_clay: fdm::assign_cam_clay(model, zones, material.cam_clay, density); break;
  }
  if (material.pore_fluid_stiffness > 0.0) fdm::set_pore_fluid(model, zones, material.pore_fluid_stiffness);
}

void set_material_initial_state(fdm::FdmModel& model, const std::vector<std::int32_t>& zones,
                                const MaterialParameters& material) {
  if (material.model != fdm::ConstitutiveModel::modified_cam_clay) return;
  const CamClayInitialState& s = material.cam_clay_state;
  fdm::set_cam_clay_state(model, zones, s.overconsolidation_ratio, s.nc_line_volume, s.initial_void_ratio);
}

}  // namespace demfdm::fdm_config
