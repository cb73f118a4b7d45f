#include "demfdm/dem_config/scene_kind.hpp"

namespace demfdm::dem_config {

SceneKind scene_kind_of(const ScenarioTable& root) {
  const auto dem = root.optional_table("dem");
  return dem && dem->contains("scene") ? SceneKind::kStandalone : SceneKind::kCoupled;
}

}  // namespace demfdm::dem_config
