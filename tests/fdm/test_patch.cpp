// Patch test (VERIFICATION.md, "FDM: continuum checks"): boundary displacements of a uniform strain field on a
// distorted grid must give that uniform strain and stress in every zone to round-off.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "demfdm/fdm/boundary_conditions.hpp"
#include "demfdm/fdm/measurement.hpp"
#include "demfdm/fdm/model.hpp"
#include "demfdm/fdm/solver.hpp"
#include "test_support.hpp"

namespace demfdm::fdm {
namespace {

constexpr double kBulk = 2.0e7;
constexpr double kShear = 8.0e6;
constexpr double kExx = 1.0e-3, kEyy = -4.0e-4, kExy = 2.5e-4;

struct ExpectedStress {
  double xx, yy, zz, xy;
};
ExpectedStress expected_stress() {
  const double a1 = kBulk + 4.0 * kShear / 3.0, a2 = kBulk - 2.0 * kShear / 3.0;
  return {a1 * kExx + a2 * kEyy, a2 * kExx + a1 * kEyy, a2 * (kExx + kEyy), 2.0 * kShear * kExy};
}

// Velocity of the uniform strain field (exx, eyy, exy) with no rotation: v = eps x per unit time.
void field_velocity(double x, double y, double& vx, double& vy) {
  vx = kExx * x + kExy * y;
  vy = kExy * x + kEyy * y;
}

FdmModel distorted_model() {
  FdmModel m = make_model(test::distorted_grid(2.0, 1.5, 6, 5, 0.3, 7));
  assign_elastic(m, all_zones(m), {kBulk, kShear}, 2000.0);
  return m;
}

std::vector<std::int32_t> boundary_nodes(const FdmModel& m) {
  return nodes_where(m.grid, [](double x, double y) {
    return std::abs(x) < 1e-12 || std::abs(x - 2.0) < 1e-12 || std::abs(y) < 1e-12 || std::abs(y - 1.5) < 1e-12;
  });
}

TEST(patch, exact_field_gives_uniform_stress_and_zero_interior_force) {
  FdmModel m = distorted_model();
  // One static cycle (dt = 1) with every node moving as the uniform field.
  for (std::int32_t i = 0; i < m.grid.node_count(); ++i) {
    double vx = 0.0, vy = 0.0;
    field_velocity(m.grid.x[i], m.grid.y[i], vx, vy);
    m.nodes.vx[i] = vx;
    m.nodes.vy[i] = vy;
  }
  for (std::int32_t i : boundary_nodes(m)) {
    prescribe_velocity(m, {i}, fixity::both, m.nodes.vx[i], m.nodes.vy[i]);
  }
  step(m);
  const ExpectedStress e = expected_stress();
  const double scale = std::abs(e.xx);
  for (std::size_t s = 0; s < m.zones.sxx.size(); ++s) {
    EXPECT_NEAR(m.zones.sxx[s], e.xx, 1e-12 * scale);
    EXPECT_NEAR(m.zones.syy[s], e.yy, 1e-12 * scale);
    EXPECT_NEAR(m.zones.szz[s], e.zz, 1e-12 * scale);
    EXPECT_NEAR(m.zones.sxy[s], e.xy, 1e-12 * scale);
  }
  // Interior nodes: the triangle forces around a node integrate a constant stress over a closed contour.
  std::vector<std::uint8_t> on_boundary(m.grid.node_count(), 0);
  for (std::int32_t i : boundary_nodes(m)) on_boundary[i] = 1;
  const double force_scale = scale * 0.3;  // stress times a zone size
  int interior = 0;
  for (std::int32_t i = 0; i < m.grid.node_count(); ++i) {
    if (on_boundary[i]) continue;
    ++interior;
    EXPECT_NEAR(m.nodes.fx[i], 0.0, 1e-13 * force_scale) << "node " << i;
    EXPECT_NEAR(m.nodes.fy[i], 0.0, 1e-13 * force_scale) << "node " << i;
  }
  EXPECT_EQ(interior, 5 * 4);
}

TEST(patch, relaxation_from_boundary_displacement_reaches_uniform_strain) {
  FdmModel m = distorted_model();
  const auto boundary = boundary_nodes(m);
  // Boundary nodes move to the uniform field in 20 cycles, then stay; the interior relaxes freely.
  constexpr int kRamp = 20;
  for (std::int32_t i : boundary) {
    double vx = 0.0, vy = 0.0;
    field_velocity(m.grid.x[i], m.grid.y[i], vx, vy);
    prescribe_velocity(m, {i}, fixity::both, vx / kRamp, vy / kRamp);
  }
  step_cycles(m, kRamp);
  fix_nodes(m, boundary, fixity::both);
  const SolveResult r = solve(m, {.ratio_limit = 1e-13, .max_cycles = 200000});
  ASSERT_TRUE(r.converged) << "ratio " << r.ratio << " after " << r.cycles;
  const ExpectedStress e = expected_stress();
  const double scale = std::abs(e.xx);
  double worst = 0.0;
  for (std::size_t s = 0; s < m.zones.sxx.size(); ++s) {
    worst = std::max({worst, std::abs(m.zones.sxx[s] - e.xx), std::abs(m.zones.syy[s] - e.yy),
                      std::abs(m.zones.szz[s] - e.zz), std::abs(m.zones.sxy[s] - e.xy)});
  }
  EXPECT_LT(worst / scale, 1e-9);
  for (std::int32_t i = 0; i < m.grid.node_count(); ++i) {
    double vx = 0.0, vy = 0.0;
    field_velocity(m.grid.x[i], m.grid.y[i], vx, vy);
    EXPECT_NEAR(m.nodes.ux[i], vx, 1e-9 * kExx);
    EXPECT_NEAR(m.nodes.uy[i], vy, 1e-9 * kExx);
  }
  for (std::int32_t z = 0; z < m.grid.zone_count(); ++z) {
    const StrainTensor eps = zone_strain(m, z);
    EXPECT_NEAR(eps.xx, kExx, 1e-9 * kExx);
    EXPECT_NEAR(eps.yy, kEyy, 1e-9 * kExx);
    EXPECT_NEAR(eps.xy, kExy, 1e-9 * kExx);
  }
  std::printf("patch relaxation: %lld cycles, max stress error %.3g (relative)\n",
              static_cast<long long>(r.cycles), worst / scale);
}

}  // namespace
}  // namespace demfdm::fdm
