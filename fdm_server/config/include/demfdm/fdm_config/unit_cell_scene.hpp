#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "demfdm/common/scenario_table.hpp"
#include "demfdm/unit_cell/unit_cell_dimensions.hpp"
#include "demfdm/fdm/unit_cell.hpp"
#include "demfdm/fdm_config/clay_settings.hpp"
#include "demfdm/fdm_config/column_settings.hpp"
#include "demfdm/fdm_config/material_parameters.hpp"

namespace demfdm::fdm_config {

// The FDM side's part of a coupled unit-cell scenario (scenarios/stone_column_unit_cell.toml): the clay,
// its grid, the footing and the coupling settings. [clay] is the FDM side's own table; [cell], [loading] and
// [coupling] are shared with the DEM side (read_unit_cell_scene says what that means for their keys).
// The two standard unit-cell load tests (loading.footing): a rigid smooth plate over the whole cell (the
// composite's stiffness) or over the column alone (its axial capacity and bulging), the clay's surface then free
// under loading.surcharge.
enum class Footing : std::uint8_t { whole_cell, column_only };

struct LoadingSettings {
  Footing footing = Footing::whole_cell;
  double surcharge = 0.0;           // Pa: on the clay's surface beside a column-only footing
  double target_settlement = 0.03;  // m
  double footing_velocity = 0.01;   // m/s (simulated time), downward
  double ramp_settlement = 0.0;     // m: the speed rises linearly from 0 over this much settlement (0: none)
  // The start (issue 11 item 4), the footing at rest: the bore's face held in cycle 1 and released onto the
  // column over release_cycles (bore_support.hpp; 0: no support, the column meets the clay's stress at once);
  // then, with start_ratio_limit > 0, loading begins once both sides' mean unbalanced force ratios are below it
  // (or at settle_cycles, the start's longest, without equilibrium: the summary says so); with 0 the start
  // lasts settle_cycles.
  std::int64_t settle_cycles = 2000;
  std::int64_t release_cycles = 0;
  double seating_stress = 0.0;        // Pa: the column-only plate's stress on the column during the start (0: at
                                      // rest; seating_plate.hpp)
  double start_ratio_limit = 0.0;
  std::int64_t hold_cycles = 0;       // cycles with the footing at rest after the target is reached
};

// How the two sides take turns (coupling.mode): serial, each cycle waits for the DEM's reply; concurrent,
// both compute at once (Jacobi style), the loads arriving one cycle later (SPEC.md, concurrent_exchange).
enum class CouplingMode : std::uint8_t { serial, concurrent };

struct CouplingSettings {
  CouplingMode mode = CouplingMode::serial;
  double time_step = 0.0;          // s; 0 = the DEM side's critical step times time_step_safety
  double time_step_safety = 0.8;
  double max_time_step = 1.0e-4;          // s; caps the automatic step (a DEM side may report a huge one)
  std::int64_t position_interval = 100;   // send interface positions every this many cycles
  std::int64_t history_interval = 50;     // cycles between history rows
  std::vector<double> snapshot_settlements = {0.005, 0.01, 0.02, 0.03};  // m
  std::int64_t checkpoint_interval = 0;   // cycles; 0: none
  double bulging_window = 0.05;           // m: depth window of the bulging numbers (bulging_profile.hpp); the scene
                                          // reader defaults it to an eighth of the cell height
  bool use_node_stiffness = true;         // add the DEM contact stiffness to the clay's mass scaling
  // Weight of that stiffness in the mass scaling. The DEM's loads act one cycle late, and a lagged spring
  // k on a mass m stepped by central differences grows by sqrt(1 + k dt^2 / m) per cycle undamped; scaling
  // the nodal mass for f k keeps that factor at sqrt(1 + 4 / f), which the local damping absorbs. The DEM's
  // node stiffness counts only the wall contacts, not the column behind them: measured on the stone-column
  // cell, f = 64 still let the exchange grow, f = 512 did not (the price: heavier, slower interface nodes).
  double stiffness_factor = 1.0;
};

struct UnitCellScene {
  UnitCellDimensions cell;
  ClaySettings clay;
  ColumnSettings column;  // [column]: a DEM column (default) or a continuum one, and its stated friction angle
  fdm::UnitCellGeometry grid;  // geometry filled from `cell`
  LoadingSettings loading;
  CouplingSettings coupling;
  std::string text;
  std::uint64_t text_hash = 0;
  std::string source;
};

// Reads [cell], [clay], [clay.grid], [column] (column_settings.hpp), [loading], [coupling]. The clay's initial state (read_clay_settings in the
// .cpp says each key's meaning): sigma'_v = clay.consolidation_stress + gamma' depth, sigma'_h = K0 sigma'_v,
// hydrostatic pore pressure from the surface; a K0 that puts it outside the model's strength or yield surface is
// refused naming clay.k0 and the admissible range. Unknown keys in [clay], the FDM side's own table, are refused; in the shared tables [cell], [loading] and [coupling] the keys read here are checked
// and others left to the DEM side; other tables are not looked at (scripts/demfdm validate checks that each
// table of a scene has one owner). Errors are ScenarioError naming the file, key, value and what is allowed.
UnitCellScene read_unit_cell_scene(const ScenarioTable& root);

// The top-level tables the FDM side owns in a coupled unit-cell scene: it refuses their unknown keys
// (`fdm_server validate --print-owned-tables` prints them, one per line).
std::span<const std::string_view> unit_cell_owned_tables();

// The built-in default scene of fdm_server (used when started without --scene): the stone-column unit cell,
// small and short enough for a conformance run.
const char* default_unit_cell_scene_text();

}  // namespace demfdm::fdm_config
