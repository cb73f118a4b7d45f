#pragma once
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include "demfdm/common/scenario_table.hpp"
#include "demfdm/fdm_config/material_parameters.hpp"
#include "demfdm/unit_cell/unit_cell_dimensions.hpp"

namespace demfdm::fdm_config {

// What the column of a unit cell is (column.model): a DEM assembly coupled through the interface (the main
// job); the elastic continuum that plays the DEM side in the coupling check (tests/continuum_column, its
// [column.elastic] is that program's: scenarios/elastic_unit_cell_coupled.toml), coupled alike; or a
// Mohr-Coulomb continuum in the same FDM grid as the clay (the continuum column to compare with, run by
// `fdm_server run`: scenarios/stone_column_continuum.toml).
enum class ColumnModel : std::uint8_t { dem, elastic_continuum, continuum };

struct ColumnSettings {
  ColumnModel model = ColumnModel::dem;
  // The column material's peak friction angle (degrees) as the scenario states it: [column] friction_angle for
  // a DEM column (its calibrated peak, e.g. scenarios/gravel_calibration.toml's [measured]), the continuum's own
  // for a continuum column. Not stated: NaN, and the closed-form plausibility band (column_plausibility.hpp) is
  // left out of the results rather than guessed.
  double friction_angle_deg = std::numeric_limits<double>::quiet_NaN();
  MaterialParameters continuum;  // model == continuum: [column.continuum], a Mohr-Coulomb material
  double continuum_density = 0.0;  // kg/m^3 (model == continuum)
  bool is_continuum() const { return model == ColumnModel::continuum; }
  bool states_friction_angle() const { return !std::isnan(friction_angle_deg); }
};

// Reads the optional [column] table of a unit-cell scene (absent: a DEM column, no stated angle):
//   model            "dem" (default), "elastic_continuum" (the coupling check's stand-in; [column.elastic] is
//                    its table, not read here) or "continuum"
//   friction_angle   deg, 0 < phi < 85: the DEM column's peak angle as calibrated (model = "dem" only)
//   [column.continuum] (model = "continuum", required): young, poisson (or bulk_modulus, shear_modulus),
//                    friction_angle (0, 85) deg, dilation_angle [0, friction_angle], cohesion >= 0,
//                    tension_limit (0), density > 0 (kg/m^3): the Mohr-Coulomb keys of material_parameters.hpp
// A continuum column needs a column (cell.column_length > 0) and is drained (gravel: no pore_fluid_stiffness).
// Errors are ScenarioError naming the key and what is allowed.
ColumnSettings read_column_settings(const std::optional<ScenarioTable>& column, const UnitCellDimensions& cell);

}  // namespace demfdm::fdm_config
