#include "demfdm/fdm_coupled/start_state.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "demfdm/fdm_coupled/state_stream.hpp"

namespace demfdm::fdm_coupled {

void measure_column_lateral_stress(const fdm::FdmModel& m, const std::vector<std::int32_t>& load_nodes,
                                   const std::vector<double>& fx, const fdm_config::UnitCellScene& scene,
                                   StartState& state) {
  const double b = scene.grid.column_half_width, H = scene.cell.height;
  const double tol = 1e-9 * std::max(b, H);
  std::vector<std::size_t> side;  // indices into load_nodes of column-side nodes
  for (std::size_t k = 0; k < load_nodes.size() && k < fx.size(); ++k) {
    if (std::abs(m.grid.x[static_cast<std::size_t>(load_nodes[k])] - b) <= tol) side.push_back(k);
  }
  // Top to bottom by initial height.
  std::sort(side.begin(), side.end(), [&](std::size_t p, std::size_t q) {
    return m.grid.y[static_cast<std::size_t>(load_nodes[p])] > m.grid.y[static_cast<std::size_t>(load_nodes[q])];
  });
  const auto& c = scene.clay;
  const double unit_weight = (c.density - c.water_density) * c.gravity;  // gamma'
  state.depth.clear();
  state.column_lateral_stress.clear();
  state.clay_k0_stress.clear();
  double force = 0.0, k0_force = 0.0;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  auto at = [&](std::size_t s) { return static_cast<std::size_t>(load_nodes[side[s]]); };
  for (std::size_t s = 0; s < side.size(); ++s) {
    const std::size_t i = at(s);
    // Half of each neighbouring side segment on the present geometry.
    double tributary = 0.0;
    for (const std::size_t n : {s > 0 ? s - 1 : s, s + 1 < side.size() ? s + 1 : s}) {
      if (n == s) continue;
      tributary += 0.5 * std::hypot(m.nodes.x[at(n)] - m.nodes.x[i], m.nodes.y[at(n)] - m.nodes.y[i]);
    }
    if (!(tributary > 0.0)) continue;
    const double depth = H - m.grid.y[i];
    const double k0_stress = c.k0 * (c.consolidation_stress + unit_weight * depth);
    const double lateral = fx[side[s]] / tributary;
    state.depth.push_back(depth);
    state.column_lateral_stress.push_back(lateral);
    state.clay_k0_stress.push_back(k0_stress);
    force += fx[side[s]];
    k0_force += k0_stress * tributary;
    if (k0_stress > 0.0) {
      lo = std::min(lo, lateral / k0_stress);
      hi = std::max(hi, lateral / k0_stress);
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  state.lateral_over_k0 = k0_force > 0.0 ? force / k0_force : nan;
  state.lateral_over_k0_min = std::isfinite(lo) ? lo : nan;
  state.lateral_over_k0_max = std::isfinite(hi) ? hi : nan;
}

void StartState::save(std::ostream& o) const {
  put<std::uint8_t>(o, measured ? 1 : 0);
  put(o, cycles);
  put<std::uint8_t>(o, converged ? 1 : 0);
  for (double v : {fdm_mean_unbalanced_force_ratio, fdm_unbalanced_force_ratio, dem_unbalanced_force_ratio,
                   column_vertical_stress, seating_stress, lateral_over_k0, lateral_over_k0_min, lateral_over_k0_max}) {
    put(o, v);
  }
  put_vector(o, depth);
  put_vector(o, column_lateral_stress);
  put_vector(o, clay_k0_stress);
}

void StartState::load(std::istream& i, std::uint64_t limit) {
  measured = get<std::uint8_t>(i) != 0;
  cycles = get<std::int64_t>(i);
  converged = get<std::uint8_t>(i) != 0;
  for (double* v : {&fdm_mean_unbalanced_force_ratio, &fdm_unbalanced_force_ratio, &dem_unbalanced_force_ratio,
                    &column_vertical_stress, &seating_stress, &lateral_over_k0, &lateral_over_k0_min,
                    &lateral_over_k0_max}) {
    *v = get<double>(i);
  }
  get_vector(i, depth, limit);
  get_vector(i, column_lateral_stress, limit);
  get_vector(i, clay_k0_stress, limit);
}

}  // namespace demfdm::fdm_coupled
