#pragma once
#include "demfdm/common/scenario_table.hpp"

namespace demfdm::dem_config {

// The two kinds of scenario the DEM side reads. A standalone scene (`dem_server run`) names itself with
// [dem] scene = "biaxial" | "column_in_box" and is read whole by the DEM side; a coupled scene has no
// dem.scene, and the DEM side reads its [dem] table only (table_ownership.hpp).
enum class SceneKind { kStandalone, kCoupled };

// kStandalone when the scenario has a dem.scene key, kCoupled otherwise.
SceneKind scene_kind_of(const ScenarioTable& root);

}  // namespace demfdm::dem_config
