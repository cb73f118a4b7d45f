#pragma once
// Prandtl strip footing on weightless Tresca clay (VERIFICATION.md): q_u = (2 + pi) c_u. Half domain by
// symmetry; a smooth rigid footing of half width w pushed down at constant velocity; grid graded toward the
// footing edge, `refinement` multiplies the zone counts.
#include <cmath>
#include <cstdint>

#include "demfdm/fdm/boundary_conditions.hpp"
#include "demfdm/fdm/grid_generation.hpp"
#include "demfdm/fdm/measurement.hpp"
#include "demfdm/fdm/solver.hpp"

namespace demfdm::fdm::test {

struct PrandtlResult {
  double bearing_factor = 0.0;  // q_u / c_u at the end of the push
  std::int64_t zones = 0;
  std::int64_t cycles = 0;
};

inline constexpr double kPrandtlHalfWidth = 1.0;
inline constexpr double kPrandtlStrength = 1.0e4;

inline FdmModel prandtl_model(int refinement, std::vector<std::int32_t>& footing) {
  constexpr double w = kPrandtlHalfWidth, width = 6.0, depth = 4.0;
  const int n = refinement;
  const auto x_lines = join_lines(graded_lines(0.0, w, 10 * n, std::pow(0.9, 1.0 / n)),
                                  graded_lines(w, width, 20 * n, std::pow(1.12, 1.0 / n)));
  const auto y_lines = graded_lines(0.0, depth, 18 * n, std::pow(0.88, 1.0 / n));
  FdmModel m = make_model(make_rectangular_grid(x_lines, y_lines));
  assign_mohr_coulomb(m, all_zones(m), {1.0e7, 3.0e6, kPrandtlStrength, 0.0, 0.0, 0.0}, 1800.0);
  fix_nodes(m, nodes_at_y(m.grid, 0.0), fixity::both);
  fix_nodes(m, nodes_at_x(m.grid, 0.0), fixity::x);
  fix_nodes(m, nodes_at_x(m.grid, width), fixity::x);
  footing = nodes_where(m.grid, [&](double x, double y) { return std::abs(y - depth) < 1e-9 && x <= w + 1e-9; });
  return m;
}

inline double footing_pressure(const FdmModel& m, const std::vector<std::int32_t>& footing) {
  double fx = 0.0, fy = 0.0;
  support_force(m, footing, fx, fy);
  return -fy / kPrandtlHalfWidth;
}

// Pushes the footing `settlement` at `speed` per cycle (far enough for the mechanism to form), then holds it
// and relaxes to equilibrium (unbalanced force ratio 1e-5): the held load is the static one, free of the
// loading-rate overshoot a constant push carries in static relaxation. Returns it in units of c_u.
inline PrandtlResult run_prandtl(int refinement, double settlement = 0.05, double speed = 4e-6) {
  std::vector<std::int32_t> footing;
  FdmModel m = prandtl_model(refinement, footing);
  prescribe_velocity(m, footing, fixity::y, 0.0, -speed);
  step_cycles(m, static_cast<std::int64_t>(settlement / speed));
  fix_nodes(m, footing, fixity::y);
  solve(m, {.ratio_limit = 1e-5, .max_cycles = 400000});
  return {footing_pressure(m, footing) / kPrandtlStrength, m.grid.zone_count(), m.cycle};
}

}  // namespace demfdm::fdm::test
