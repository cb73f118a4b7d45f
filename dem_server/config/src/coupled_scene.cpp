#include "demfdm/dem_config/coupled_scene.hpp"

#include "demfdm/dem_config/dem_column_table.hpp"
#include "demfdm/dem_config/refused_key.hpp"
#include "demfdm/dem_config/table_ownership.hpp"

namespace demfdm::dem_config {

CoupledDemScene read_coupled_dem_scene(const ScenarioTable& root) {
  CoupledDemScene s;
  const ScenarioTable dem = root.table("dem");
  refuse_key(dem, "scene", "names a standalone scene (dem_server run SCENE --out DIR); a coupled scene has none");
  s.common = read_dem_common(dem, SceneKind::kCoupled);
  s.column = read_coupled_column(dem.table("column"), s.common.gradation);
  for (const std::string& table : coupled_table_ownership().owned) root.table(table).finish();
  return s;
}

const char* default_coupled_dem_scene_text() {
  return R"(# Built-in default scene of dem_server: a fine gravel deposited in two layers (quick, for conformance runs).
[dem]
seed = 1
gravity = [0.0, -9.81]
local_damping = 0.7
[dem.ball]
density = 2650.0
kn = 1.0e6
ks = 5.0e5
friction = 0.5
[dem.wall]
kn = 1.0e6
ks = 5.0e5
friction = 0.3
[dem.gradation]
radius_min = 0.5e-3
radius_max = 0.75e-3
[dem.column]
layers = 4
porosity = 0.2
tamp_stress = 20.0e3
tamp_cycles = 500
settle_ratio = 5.0e-2
max_settle_cycles = 1500
)";
}

}  // namespace demfdm::dem_config
