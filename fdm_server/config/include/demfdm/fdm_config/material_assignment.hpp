#pragma once
#include <cstdint>
#include <vector>

#include "demfdm/fdm/model.hpp"
#include "demfdm/fdm_config/material_parameters.hpp"

namespace demfdm::fdm_config {

// Gives `zones` the material (its model, parameters and pore fluid) at `density` (kg/m^3): the same for a
// standalone scene's [[fdm.materials]] and a coupled scene's clay.
void assign_material(fdm::FdmModel& model, const std::vector<std::int32_t>& zones, const MaterialParameters& material,
                     double density);

// The state a model needs beyond the stresses (Cam clay: p_c and v); call once the initial stresses are set.
void set_material_initial_state(fdm::FdmModel& model, const std::vector<std::int32_t>& zones,
                                const MaterialParameters& material);

}  // namespace demfdm::fdm_config
