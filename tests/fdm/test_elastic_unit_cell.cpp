// Exact linear-elastic plane-strain unit cell with an elastic column (VERIFICATION.md, "Stone column unit
// cell"): average vertical stress q = M_eq eps and stress concentration ratio n within 0.5 %.
#include <gtest/gtest.h>

#include <cmath>

#include "demfdm/test_support/exact_unit_cell.hpp"
#include "demfdm/fdm/boundary_conditions.hpp"
#include "demfdm/fdm/grid_generation.hpp"
#include "demfdm/fdm/measurement.hpp"
#include "demfdm/fdm/solver.hpp"
#include "test_support.hpp"

namespace demfdm::fdm {
namespace {

TEST(elastic_unit_cell, average_stress_and_concentration_ratio_match_exact_solution) {
  constexpr double b = 0.2, B = 1.0, H = 2.0, settlement = 0.004;
  constexpr double Kc = 4.0e7, Gc = 2.0e7, Ks = 5.0e6, Gs = 1.5e6;
  const auto x_lines = join_lines(graded_lines(0.0, b, 4, 1.0), graded_lines(b, B, 12, 1.1));
  FdmModel m = make_model(make_rectangular_grid(x_lines, graded_lines(0.0, H, 12, 1.0)));
  const auto [column, soil] = test::split_cell_zones(m.grid, b);
  assign_elastic(m, column, {Kc, Gc}, 2000.0);
  assign_elastic(m, soil, {Ks, Gs}, 1800.0);
  fix_nodes(m, nodes_at_y(m.grid, 0.0), fixity::y);
  fix_nodes(m, nodes_at_x(m.grid, 0.0), fixity::x);
  fix_nodes(m, nodes_at_x(m.grid, B), fixity::x);
  const auto top = nodes_at_y(m.grid, H);
  constexpr int kRamp = 50;
  prescribe_velocity(m, top, fixity::y, 0.0, -settlement / kRamp);
  step_cycles(m, kRamp);
  fix_nodes(m, top, fixity::y);
  const SolveResult r = solve(m, {.ratio_limit = 1e-10, .max_cycles = 200000});
  ASSERT_TRUE(r.converged) << r.ratio;

  const double eps = -settlement / H;
  const ExactUnitCellSolution exact =
      exact_plane_strain_unit_cell(b / B, Kc - 2.0 * Gc / 3.0, Gc, Ks - 2.0 * Gs / 3.0, Gs, eps);
  double fx = 0.0, fy = 0.0;
  support_force(m, top, fx, fy);
  const double q = fy / B;  // support pushes down: negative like the exact compressive q
  const double sigma_column = zone_total_stress(m, column.front()).yy;
  const double sigma_soil = zone_total_stress(m, soil.back()).yy;
  const double n = sigma_column / sigma_soil;
  std::printf("unit cell: %lld cycles, q %.6g (exact %.6g), n %.6g (exact %.6g)\n", static_cast<long long>(r.cycles),
              q, exact.average_vertical_stress, n, exact.stress_concentration_ratio);
  EXPECT_NEAR(q / exact.average_vertical_stress, 1.0, 0.005);
  EXPECT_NEAR(n / exact.stress_concentration_ratio, 1.0, 0.005);
  // Every zone of each material carries the uniform stress of the exact solution.
  for (std::int32_t z : column) EXPECT_NEAR(zone_total_stress(m, z).yy / exact.column_vertical_stress, 1.0, 0.005);
  for (std::int32_t z : soil) EXPECT_NEAR(zone_total_stress(m, z).yy / exact.soil_vertical_stress, 1.0, 0.005);
}

}  // namespace
}  // namespace demfdm::fdm
