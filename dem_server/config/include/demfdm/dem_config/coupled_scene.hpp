#pragma once
#include "demfdm/common/scenario_table.hpp"
#include "demfdm/dem/assembly_generation.hpp"
#include "demfdm/dem_config/dem_scene_common.hpp"

namespace demfdm::dem_config {

// The DEM side's part of a coupled scenario: [dem] (model settings, ball and wall materials, gradation, seed,
// dem.output.history_interval; dem_scene_common.hpp) and [dem.column] (how the column is built in its bore;
// dem_column_table.hpp). The other tables are not the DEM side's (table_ownership.hpp) and are not read.
struct CoupledDemScene {
  DemSceneCommon common;
  dem::ColumnBuilding column;
};

// Reads [dem] and refuses any key in it that is not read (ScenarioTable::finish on each owned table); throws
// ScenarioError naming file, key, value and what is allowed. A dem.scene key (a standalone scene) is refused.
CoupledDemScene read_coupled_dem_scene(const ScenarioTable& root);

// Built-in default scene (dem_server without --scene): a fine gravel, quick to deposit, for conformance runs.
const char* default_coupled_dem_scene_text();

}  // namespace demfdm::dem_config
