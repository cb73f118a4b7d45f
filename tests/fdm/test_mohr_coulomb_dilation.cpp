// Dilatant Mohr-Coulomb (psi > 0): the flow rule's volume change in a homogeneous state, and a dilatant column in
// the grid staying stable (the mixed discretization's mean-stress averaging, solver.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "demfdm/fdm/boundary_conditions.hpp"
#include "demfdm/fdm/grid_generation.hpp"
#include "demfdm/fdm/initial_stress.hpp"
#include "demfdm/fdm/measurement.hpp"
#include "demfdm/fdm/mohr_coulomb_model.hpp"
#include "demfdm/fdm/solver.hpp"
#include "test_support.hpp"

namespace demfdm::fdm {
namespace {

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

// A block in plane-strain biaxial compression at a constant lateral pressure, smooth platens: once at its
// strength the stress stays put (perfect plasticity), every further strain is plastic, and the flow rule
// g = sigma_1 - N_psi sigma_3 gives d eps_3 / d eps_1 = -N_psi (FLAC's Mohr-Coulomb): here d eps_xx / d eps_yy.
TEST(mohr_coulomb_dilation, steady_plastic_flow_follows_the_dilation_angle) {
  constexpr double W = 1.0, H = 1.0, confining = 1.0e5, psi = 24.0;
  FdmModel m = make_model(make_rectangular_grid(graded_lines(0.0, W, 2, 1.0), graded_lines(0.0, H, 2, 1.0)));
  assign_mohr_coulomb(m, all_zones(m), {2.5e7, 1.15e7, 0.0, radians(42.0), radians(psi), 0.0}, 2000.0);
  set_zone_stress(m, all_zones(m), -confining, -confining, -confining, 0.0);
  fix_nodes(m, nodes_at_y(m.grid, 0.0), fixity::y);
  fix_nodes(m, nodes_at_x(m.grid, 0.0), fixity::x);
  add_pressure(m, boundary_edges_where(m.grid, [&](double x, double) { return std::abs(x - W) < 1e-9; }, confining));
  const auto top = nodes_at_y(m.grid, H);
  prescribe_velocity(m, top, fixity::y, 0.0, -1.0e-6);
  step_cycles(m, 30000);  // 30 mm: yield at ~13 mm (E / (1 - nu^2) ~ 30 MPa, (N_phi - 1) 100 kPa ~ 400 kPa)
  const std::int32_t corner = nodes_at_x(m.grid, W).back();  // top right
  const double ux0 = m.nodes.ux[corner], uy0 = m.nodes.uy[corner];
  step_cycles(m, 20000);
  const double ratio = (m.nodes.ux[corner] - ux0) / W / ((m.nodes.uy[corner] - uy0) / H);
  const double s = std::sin(radians(psi));
  std::printf("d eps_xx / d eps_yy = %.5f (-N_psi = %.5f)\n", ratio, -(1.0 + s) / (1.0 - s));
  EXPECT_NEAR(ratio / (-(1.0 + s) / (1.0 - s)), 1.0, 0.01);
}

// The column of scenarios/elastic_unit_cell_monolithic.toml (b = 0.03 m in B = 0.15 m, H = 0.4 m, clay E = 3 MPa,
// nu = 0.3) as cohesionless Mohr-Coulomb gravel, phi = 42 deg, psi = 24 deg (scenarios/gravel_calibration.toml's
// peak): the plate pushed 0.4 mm and held. Without the overlay mean-stress averaging this stopped on a node moving
// a quarter zone per cycle within 400 cycles. It must settle to equilibrium, its zones on or inside the yield
// surface, and the dilatant column, pushing the clay aside, must carry more than the same column without
// dilation (psi = 0).
double column_stress(double psi_deg) {
  constexpr double b = 0.03, B = 0.15, H = 0.4;
  const auto x_lines = join_lines(graded_lines(0.0, b, 4, 1.0), graded_lines(b, B, 12, 1.1));
  FdmModel m = make_model(make_rectangular_grid(x_lines, graded_lines(0.0, H, 16, 1.0)));
  const auto [column, soil] = test::split_cell_zones(m.grid, b);
  const MohrCoulombProperties gravel{2.5e7, 1.1538461538e7, 0.0, radians(42.0), radians(psi_deg), 0.0};
  assign_mohr_coulomb(m, column, gravel, 2000.0);
  assign_elastic(m, soil, {2.5e6, 1.1538461538e6}, 1700.0);
  fix_nodes(m, nodes_at_y(m.grid, 0.0), fixity::y);
  fix_nodes(m, nodes_at_x(m.grid, 0.0), fixity::x);
  fix_nodes(m, nodes_at_x(m.grid, B), fixity::x);
  const auto top = nodes_at_y(m.grid, H);
  prescribe_velocity(m, top, fixity::y, 0.0, -2.0e-7);
  step_cycles(m, 2000);
  fix_nodes(m, top, fixity::y);
  const SolveResult r = solve(m, {.ratio_limit = 1e-5, .max_cycles = 400000});
  EXPECT_TRUE(r.converged) << r.ratio;
  const MohrCoulombConstants k = make_mohr_coulomb_constants(gravel);
  double load = 0.0;
  for (std::int32_t z : column) {
    const StressTensor s = zone_effective_stress(m, z);
    // On or inside the surface to 0.1 % of the zone's stress (the zone's mean over its triangles, each returned
    // to the surface and then given the overlay's mean stress): an isotropic compression of that size more
    // makes it admissible.
    const double d = 1e-3 * (std::abs(s.xx) + std::abs(s.yy) + std::abs(s.zz)) + 1.0;
    EXPECT_TRUE(mohr_coulomb_admissible(s.xx - d, s.yy - d, s.zz - d, s.xy, k)) << "zone " << z;
    if (m.grid.y[static_cast<std::size_t>(m.grid.zone_nodes[4 * static_cast<std::size_t>(z)])] > 0.35) {
      load -= s.yy;
    }
  }
  return load;
}

TEST(mohr_coulomb_dilation, dilatant_column_in_the_unit_cell_reaches_equilibrium) {
  const double dilatant = column_stress(24.0);
  const double isochoric = column_stress(0.0);
  std::printf("column stress sum near the top: psi 24 deg %.5g, psi 0 %.5g\n", dilatant, isochoric);
  EXPECT_GT(dilatant, isochoric);
}

}  // namespace
}  // namespace demfdm::fdm
