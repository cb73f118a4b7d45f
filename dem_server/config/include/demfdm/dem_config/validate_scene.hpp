#pragma once
#include "demfdm/common/scenario_table.hpp"

namespace demfdm::dem_config {

// `dem_server validate SCENE`: reads the scenario as its kind (scene_kind.hpp) would be read by `dem_server run`
// or the coupled server, without running anything. Throws ScenarioError for what those would refuse.
void validate_scene(const ScenarioTable& root);

}  // namespace demfdm::dem_config
