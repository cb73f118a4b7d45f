#pragma once
#include "demfdm/common/scenario_table.hpp"
#include "demfdm/dem_config/coupled_scene.hpp"

namespace demfdm::dem_config {

// What `dem_server validate` checks beyond each key's own range, so that a scene it accepts either runs or
// fails for a numerical reason, never for an input it could have checked (issue 13):
//   - the gradation's radii, each against its own key: a grain must fit the column's half width;
//   - the particle count the column needs, estimated before generation (the column's area, b_c L, times the
//     solid fraction 1 - n over the mean grain's area) against dem.column.max_balls;
//   - ball density and contact stiffnesses whose masses, contact forces (summed over all grains and contacts)
//     or critical time step (sqrt(m_min / k), Cundall & Strack 1979) leave the range of finite, normal doubles.
// Throws ScenarioError naming the key, the value and what would be allowed.
void check_dem_scene_limits(const ScenarioTable& root, const CoupledDemScene& scene);

}  // namespace demfdm::dem_config
