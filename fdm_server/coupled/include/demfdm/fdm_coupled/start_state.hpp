#pragma once
#include <cstdint>
#include <istream>
#include <ostream>
#include <vector>

#include "demfdm/fdm/model.hpp"
#include "demfdm/fdm_config/unit_cell_scene.hpp"

namespace demfdm::fdm_coupled {

// The pair's state at the end of the start (issue 11 item 4), the footing about to move: how close to
// equilibrium both sides came, and the column's lateral stress on the clay against the clay's own K0 stress.
struct StartState {
  bool measured = false;
  std::int64_t cycles = 0;         // the start's length
  bool converged = false;          // ended on loading.start_ratio_limit, not on settle_cycles
  double fdm_mean_unbalanced_force_ratio = 0.0, fdm_unbalanced_force_ratio = 0.0, dem_unbalanced_force_ratio = 0.0;
  double column_vertical_stress = 0.0;  // Pa: the plate's stress on the column
  double seating_stress = 0.0;          // Pa: what the plate sought (0: at rest)
  // Per column-side node, top to bottom: depth below the surface (m), the grains' lateral effective stress on
  // the clay (the DEM loads over the node's tributary length, Pa) and the clay's K0 sigma'_v0 there (Pa).
  std::vector<double> depth, column_lateral_stress, clay_k0_stress;
  // Over the column side: the grains' lateral force over the K0 force (their integrals), and the node ratios'
  // least and largest (nodes with K0 sigma'_v0 > 0).
  double lateral_over_k0 = 0.0, lateral_over_k0_min = 0.0, lateral_over_k0_max = 0.0;

  // Checkpoint state (a run resumed after its start still reports it); `limit` bounds the profiles' length.
  void save(std::ostream& out) const;
  void load(std::istream& in, std::uint64_t limit);
};

// The lateral part of StartState from the loads acting on the interface nodes (N/m per node, load_nodes'
// order) on the present geometry: nodes on the column side (initial x = b) only, each with half its two side
// segments; the K0 stress from the clay's initial state (clay_settings.hpp: sigma'_v0 = consolidation stress +
// gamma' depth, sigma'_h0 = k0 sigma'_v0).
void measure_column_lateral_stress(const fdm::FdmModel& model, const std::vector<std::int32_t>& load_nodes,
                                   const std::vector<double>& fx, const fdm_config::UnitCellScene& scene,
                                   StartState& state);

}  // namespace demfdm::fdm_coupled
