// Dynamic mode (physical masses, critical step), large-strain objectivity (Jaumann rotation), geostatic
// initial stress, Mohr-Coulomb return properties and unbounded-growth detection.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "demfdm/core/instability_error.hpp"
#include "demfdm/fdm/boundary_conditions.hpp"
#include "demfdm/fdm/grid_generation.hpp"
#include "demfdm/fdm/initial_stress.hpp"
#include "demfdm/fdm/measurement.hpp"
#include "demfdm/fdm/mohr_coulomb_model.hpp"
#include "demfdm/fdm/solver.hpp"

namespace demfdm::fdm {
namespace {

TEST(dynamics, shear_column_fundamental_period_is_four_h_over_vs) {
  // A soil column in simple shear (all vertical motion fixed, base fixed) released in its first mode
  // vx = V0 sin(pi y / 2H) vibrates with period T = 4 H / V_s, V_s = sqrt(G / rho).
  constexpr double H = 10.0, G = 1.0e7, rho = 2000.0;
  FdmModel m = make_model(make_rectangular_grid(graded_lines(0.0, 1.0, 2, 1.0), graded_lines(0.0, H, 40, 1.0)));
  assign_elastic(m, all_zones(m), {2.0e7, G}, rho);
  m.settings.time_step_mode = TimeStepMode::dynamic;
  m.settings.local_damping = 0.0;
  fix_nodes(m, nodes_where(m.grid, [](double, double) { return true; }), fixity::y);
  fix_nodes(m, nodes_at_y(m.grid, 0.0), fixity::x);
  for (std::int32_t i = 0; i < m.grid.node_count(); ++i) {
    m.nodes.vx[i] = 0.01 * std::sin(0.5 * std::numbers::pi * m.grid.y[i] / H);
  }
  const std::int32_t top = m.grid.node_count() - 1;
  // Zero crossings of the top velocity (downward in time) are half a period apart.
  std::vector<double> crossings;
  double previous = m.nodes.vx[top];
  while (crossings.size() < 5 && m.cycle < 1000000) {
    step(m);
    const double v = m.nodes.vx[top];
    if ((previous > 0.0) != (v > 0.0)) {
      // Linear interpolation of the crossing time (velocities live at half steps).
      const double t1 = m.time - 0.5 * m.time_step;
      crossings.push_back(t1 - m.time_step * v / (v - previous));
    }
    previous = v;
  }
  ASSERT_EQ(crossings.size(), 5u);
  const double period = 0.5 * (crossings[4] - crossings[0]);
  const double exact = 4.0 * H / std::sqrt(G / rho);
  std::printf("shear column: period %.6f s (closed form %.6f), dt %.3g s\n", period, exact, m.time_step);
  EXPECT_NEAR(period / exact, 1.0, 0.005);
}

TEST(large_strain, rigid_rotation_rotates_the_stress_objectively) {
  // A prestressed zone (sxx = s0) turned rigidly by 90 degrees must end with syy = s0, sxx = 0 (Jaumann).
  constexpr double s0 = -1.0e5;
  FdmModel m = make_model(make_rectangular_grid(graded_lines(-0.5, 0.5, 1, 1.0), graded_lines(-0.5, 0.5, 1, 1.0)));
  assign_elastic(m, all_zones(m), {1.0e5, 1.0e5}, 1000.0);
  m.settings.strain_mode = StrainMode::large;
  set_zone_stress(m, all_zones(m), s0, 0.0, 0.0, 0.0);
  constexpr int kCycles = 4000;
  const double omega = 0.5 * std::numbers::pi / kCycles;  // rad per cycle (static mode, dt = 1)
  for (int k = 0; k < kCycles; ++k) {
    // Midpoint rule for the rigid rotation: velocity at the rotated half-step position, so radii are kept.
    for (std::int32_t i = 0; i < 4; ++i) {
      const double c = std::cos(0.5 * omega), s = std::sin(0.5 * omega);
      const double xh = c * m.nodes.x[i] - s * m.nodes.y[i];
      const double yh = s * m.nodes.x[i] + c * m.nodes.y[i];
      prescribe_velocity(m, {i}, fixity::both, -omega * yh, omega * xh);
    }
    step(m);
  }
  const StressTensor st = zone_total_stress(m, 0);
  std::printf("rigid rotation: sxx %.4g syy %.4g sxy %.4g (s0 %.4g)\n", st.xx, st.yy, st.xy, s0);
  EXPECT_NEAR(st.yy / s0, 1.0, 0.005);
  EXPECT_NEAR(st.xx / s0, 0.0, 0.005);
  EXPECT_NEAR(st.xy / s0, 0.0, 0.005);
  EXPECT_NEAR(m.nodes.x[3], -0.5, 1e-3);  // corner (0.5, 0.5) went to (-0.5, 0.5)
  EXPECT_NEAR(m.nodes.y[3], 0.5, 1e-3);
}

TEST(initial_stress, geostatic_column_is_in_equilibrium) {
  constexpr double H = 10.0, rho = 1800.0, g = 9.81, nu = 0.3;
  const double k0 = nu / (1.0 - nu);  // laterally confined elastic column
  const double E = 1.0e7, K = E / (3.0 * (1.0 - 2.0 * nu)), G = E / (2.0 * (1.0 + nu));
  FdmModel m = make_model(make_rectangular_grid(graded_lines(0.0, 1.0, 2, 1.0), graded_lines(0.0, H, 20, 1.0)));
  assign_elastic(m, all_zones(m), {K, G}, rho);
  m.settings.gravity_y = -g;
  set_gravity_stress(m, all_zones(m), H, 0.0, k0);
  fix_nodes(m, nodes_at_y(m.grid, 0.0), fixity::both);
  fix_nodes(m, nodes_at_x(m.grid, 0.0), fixity::x);
  fix_nodes(m, nodes_at_x(m.grid, 1.0), fixity::x);
  const SolveResult r = solve(m, {.ratio_limit = 1e-7});
  ASSERT_TRUE(r.converged);
  for (std::int32_t z = 0; z < m.grid.zone_count(); ++z) {
    double cx = 0.0, cy = 0.0;
    zone_center(m.grid, z, cx, cy);
    const double sv = -rho * g * (H - cy);
    const StressTensor s = zone_total_stress(m, z);
    EXPECT_NEAR(s.yy, sv, 0.01 * rho * g * H);
    EXPECT_NEAR(s.xx, k0 * sv, 0.01 * rho * g * H);
  }
  // Settlement from switching gravity on over a stress-free column would be rho g H^2 / (2 M); the
  // pre-stressed column barely moves.
  const double free_settlement = rho * g * H * H / (2.0 * (K + 4.0 * G / 3.0));
  double max_u = 0.0;
  for (double u : m.nodes.uy) max_u = std::max(max_u, std::abs(u));
  std::printf("geostatic: %lld cycles, max |uy| %.3g m (vs %.3g m without initial stress)\n",
              static_cast<long long>(r.cycles), max_u, free_settlement);
  EXPECT_LT(max_u, 0.02 * free_settlement);
  // The same column without the initial stress settles under its weight: gravity does act.
  FdmModel unstressed = make_model(m.grid);
  assign_elastic(unstressed, all_zones(unstressed), {K, G}, rho);
  unstressed.settings.gravity_y = -g;
  fix_nodes(unstressed, nodes_at_y(m.grid, 0.0), fixity::both);
  fix_nodes(unstressed, nodes_at_x(m.grid, 0.0), fixity::x);
  fix_nodes(unstressed, nodes_at_x(m.grid, 1.0), fixity::x);
  ASSERT_TRUE(solve(unstressed, {.ratio_limit = 1e-7}).converged);
  EXPECT_NEAR(-unstressed.nodes.uy.back() / free_settlement, 1.0, 0.01);
}

TEST(mohr_coulomb, shear_return_lands_on_the_surface_keeping_mean_stress_without_dilation) {
  const double phi = 30.0 * std::numbers::pi / 180.0;
  const MohrCoulombConstants k = make_mohr_coulomb_constants({1.0e8, 5.0e7, 1.0e4, phi, 0.0, 1.0e4});
  double sxx = -4.0e5, syy = -1.0e5, szz = -1.5e5, sxy = 4.0e4;
  ASSERT_FALSE(mohr_coulomb_admissible(sxx, syy, szz, sxy, k));
  const double mean_before = sxx + syy + szz;
  const double angle_before = std::atan2(2.0 * sxy, sxx - syy);
  EXPECT_EQ(mohr_coulomb_return(sxx, syy, szz, sxy, k), plastic_state::shear_now);
  const double c = 0.5 * (sxx + syy), r = std::hypot(0.5 * (sxx - syy), sxy);
  const double s1 = std::min(c - r, szz), s3 = std::max(c + r, szz);
  EXPECT_NEAR(s1 - s3 * k.n_phi + k.cohesion_term, 0.0, 1e-9 * 3e5);
  EXPECT_NEAR(sxx + syy + szz, mean_before, 1e-9 * 3e5);  // psi = 0: no plastic volume change
  EXPECT_NEAR(std::atan2(2.0 * sxy, sxx - syy), angle_before, 1e-12);  // coaxial
}

TEST(mohr_coulomb, tension_return_sets_the_major_stress_to_the_limit) {
  const MohrCoulombConstants k = make_mohr_coulomb_constants({1.0e8, 5.0e7, 1.0e5, 0.5, 0.0, 2.0e4});
  double sxx = 5.0e4, syy = -1.0e4, szz = 0.0, sxy = 0.0;
  EXPECT_EQ(mohr_coulomb_return(sxx, syy, szz, sxy, k), plastic_state::tension_now);
  EXPECT_NEAR(sxx, 2.0e4, 1e-6);
}

TEST(instability, exponential_growth_of_unbalanced_force_is_detected_by_solve) {
  // Dynamic step above the stable one, a vanishing load: the unstable mode grows geometrically from
  // round-off long before any node moves far, so only the growth check can catch it early.
  FdmModel m = make_model(make_rectangular_grid(graded_lines(0.0, 1.0, 4, 1.0), graded_lines(0.0, 1.0, 4, 1.0)));
  assign_elastic(m, all_zones(m), {1.0e7, 5.0e6}, 2000.0);
  fix_nodes(m, nodes_at_y(m.grid, 0.0), fixity::both);
  m.settings.time_step_mode = TimeStepMode::dynamic;
  m.settings.local_damping = 0.0;
  m.settings.dynamic_safety = 2.6;  // 2.6 times the (conservative) Gershgorin step: just unstable
  add_nodal_load(m, 24, 1.0e-30, 0.0);
  try {
    solve(m, {.ratio_limit = 1e-300, .max_cycles = 200000});
    FAIL() << "no exception";
  } catch (const InstabilityError& e) {
    std::printf("growth: %s\n", e.what());
    EXPECT_EQ(e.quantity(), "unbalanced force");
  }
}

}  // namespace
}  // namespace demfdm::fdm
