// Lame thick-walled cylinder in plane strain (VERIFICATION.md): inner radius a, outer b, internal pressure p,
// outer face free. Quarter annulus with symmetry rollers on both axes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "demfdm/fdm/boundary_conditions.hpp"
#include "demfdm/fdm/grid_generation.hpp"
#include "demfdm/fdm/measurement.hpp"
#include "demfdm/fdm/solver.hpp"

namespace demfdm::fdm {
namespace {

TEST(lame, thick_cylinder_stresses_and_displacement_within_one_percent) {
  constexpr double a = 1.0, b = 4.0, p = 1.0e6, E = 2.0e8, nu = 0.3;
  const double bulk = E / (3.0 * (1.0 - 2.0 * nu));
  const double shear = E / (2.0 * (1.0 + nu));
  FdmModel m = make_model(make_quarter_annulus(graded_lines(a, b, 40, 1.05), 20));
  assign_elastic(m, all_zones(m), {bulk, shear}, 2000.0);
  fix_nodes(m, nodes_at_y(m.grid, 0.0), fixity::y);
  fix_nodes(m, nodes_at_x(m.grid, 0.0), fixity::x);
  add_pressure(m, boundary_edges_where(m.grid, [&](double x, double y) { return std::abs(std::hypot(x, y) - a) < 1e-9; },
                                       p));
  const SolveResult r = solve(m, {.ratio_limit = 1e-7, .max_cycles = 100000});
  ASSERT_TRUE(r.converged) << r.ratio;

  const double k = p * a * a / (b * b - a * a);
  double worst_stress = 0.0;
  for (std::int32_t z = 0; z < m.grid.zone_count(); ++z) {
    double cx = 0.0, cy = 0.0;
    zone_center(m.grid, z, cx, cy);
    const double r2 = cx * cx + cy * cy;
    const double c = cx * cx / r2, s = cy * cy / r2, cs = cx * cy / r2;
    const StressTensor st = zone_total_stress(m, z);
    const double sr = c * st.xx + s * st.yy + 2.0 * cs * st.xy;
    const double st_theta = s * st.xx + c * st.yy - 2.0 * cs * st.xy;
    // Tension positive: the closed form gives compression sigma_r < 0 and tension sigma_theta > 0.
    const double sr_exact = k * (1.0 - b * b / r2);
    const double st_exact = k * (1.0 + b * b / r2);
    worst_stress = std::max({worst_stress, std::abs(sr - sr_exact) / p, std::abs(st_theta - st_exact) / p});
  }
  double worst_u = 0.0;
  for (std::int32_t i = 0; i < m.grid.node_count(); ++i) {
    const double r_node = std::hypot(m.grid.x[i], m.grid.y[i]);
    const double ur = (m.nodes.ux[i] * m.grid.x[i] + m.nodes.uy[i] * m.grid.y[i]) / r_node;
    const double ur_exact = p * a * a * (1.0 + nu) / (E * (b * b - a * a)) * ((1.0 - 2.0 * nu) * r_node + b * b / r_node);
    worst_u = std::max(worst_u, std::abs(ur - ur_exact) / ur_exact);
  }
  std::printf("lame: %lld cycles, max stress error %.4f p, max u_r error %.4f\n", static_cast<long long>(r.cycles),
              worst_stress, worst_u);
  EXPECT_LT(worst_stress, 0.01);
  EXPECT_LT(worst_u, 0.01);
}

}  // namespace
}  // namespace demfdm::fdm
