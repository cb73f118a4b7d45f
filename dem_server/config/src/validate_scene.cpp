#include "demfdm/dem_config/validate_scene.hpp"

#include "demfdm/dem_config/coupled_scene.hpp"
#include "demfdm/dem_config/dem_scene_limits.hpp"
#include "demfdm/dem_config/scene_kind.hpp"
#include "demfdm/dem_config/standalone_scene.hpp"

namespace demfdm::dem_config {

void validate_scene(const ScenarioTable& root) {
  if (scene_kind_of(root) == SceneKind::kStandalone) {
    (void)read_standalone_scene(root);
  } else {
    check_dem_scene_limits(root, read_coupled_dem_scene(root));
  }
}

}  // namespace demfdm::dem_config
