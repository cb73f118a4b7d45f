#pragma once
#include "demfdm/common/scenario_table.hpp"
#include "demfdm/fdm_config/unit_cell_scene.hpp"

namespace demfdm::fdm_coupled {

// Bytes one zone of the unit cell's grid takes in a run, measured: 2000 x 4000 zones (8.0e6 with the default
// zones below the tip and under the column) took 4.3 GB before the DEM side connected, about 540 B per zone.
inline constexpr double kBytesPerZone = 540.0;
// Share of the machine's memory (MemTotal of /proc/meminfo) a grid may take.
inline constexpr double kMemoryShare = 0.5;

// What `fdm_server validate` checks beyond each key's own range, so that a scene it accepts either runs or
// fails for a numerical reason (issue 13):
//   - the grid's memory (zones x kBytesPerZone) against kMemoryShare of the machine's memory, refused with the
//     estimate (naming clay.grid.zones_across);
//   - the graded grid lines (fdm::graded_lines) finite and strictly increasing: a ratio r over n zones makes the
//     first zone (B - b)(r - 1)/(r^n - 1) wide, which vanishes against the coordinate for large n (e.g.
//     zones_across = 172 at across_ratio = 1.1); refused naming the zone count and its ratio.
// Throws ScenarioError naming the key.
void check_unit_cell_limits(const ScenarioTable& root, const fdm_config::UnitCellScene& scene);

}  // namespace demfdm::fdm_coupled
