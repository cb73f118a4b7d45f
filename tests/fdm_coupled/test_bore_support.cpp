// The bore's support (bore_support.hpp) on the clay cell of a K0-consolidated, saturated bed with self-weight:
//  - the reactions of the face held in cycle 1 are the clay's lateral effective stress on it: their resultant is
//    the integral of K0 sigma'_v0 = K0 (q + gamma' z) over the column's length (the pore pressure is met by the
//    column's water on the face, clay_unit_cell.cpp), i.e. K0 (q L + gamma' L^2 / 2);
//  - applied as forces (the release at w = 0) they hold the clay where it was: the face does not move;
//  - the blend is (1 - w) R + w f_dem with w = (c - 1) / release_cycles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "demfdm/common/scenario_table.hpp"
#include "demfdm/fdm/coupling.hpp"
#include "demfdm/fdm_config/unit_cell_scene.hpp"
#include "demfdm/fdm_coupled/bore_support.hpp"
#include "demfdm/fdm_coupled/clay_unit_cell.hpp"
#include "demfdm/fdm_coupled/interface_map.hpp"

namespace demfdm::fdm_coupled {
namespace {

constexpr const char* kScene = R"(
[cell]
cell_radius = 0.15
column_radius = 0.03
height = 0.4
column_length = 0.4
conversion = "column_width"
[clay]
model = "mcc"
drainage = "undrained"
density = 1750.0
water_density = 1000.0
gravity = 9.81
consolidation_stress = 1.0e5
local_damping = 0.7
[clay.mcc]
lambda = 0.19
kappa = 0.04
critical_state_ratio = 0.89
poisson = 0.25
ocr = 1.0
initial_void_ratio = 1.3
pore_fluid_stiffness = 5.0e7
[clay.grid]
zones_across = 12
across_ratio = 1.2
zones_along_column = 16
[loading]
footing = "column_only"
target_settlement = 0.03
footing_velocity = 0.2
settle_cycles = 5000
release_cycles = 1000
)";

TEST(bore_support, holds_the_k0_bed_and_hands_its_lateral_stress_over_gradually) {
  const auto table = ScenarioTable::from_string(kScene, "bore_support_test");
  const fdm_config::UnitCellScene scene = fdm_config::read_unit_cell_scene(table);
  ClayUnitCell cell = build_clay_unit_cell(scene);
  const InterfaceMap map(cell.mesh, scene.cell);
  BoreSupport support(map.load_nodes(), scene.loading.release_cycles);
  ASSERT_TRUE(support.active());
  const double dt = 7.3e-7;
  auto& m = cell.model;

  // Cycle 1: held.
  ASSERT_TRUE(support.holding(1));
  support.hold(m);
  fdm::step_coupled(m, dt);
  support.take_reactions(m);
  const auto& rx = support.reaction_x();
  const double resultant = std::accumulate(rx.begin(), rx.end(), 0.0);
  const auto& c = scene.clay;
  const double L = scene.cell.column_length, gamma_eff = (c.density - c.water_density) * c.gravity;
  const double closed = c.k0 * (c.consolidation_stress * L + 0.5 * gamma_eff * L * L);
  EXPECT_GT(c.k0, 0.7);  // the model's own K0-NC (0.760 for these parameters), not a default
  EXPECT_NEAR(resultant, closed, 1e-6 * closed) << "K0 " << c.k0;
  // The support pushes the clay away from the bore (+x) everywhere on the face.
  for (std::size_t k = 0; k < rx.size(); ++k) {
    if (std::abs(m.grid.x[static_cast<std::size_t>(map.load_nodes()[k])] - scene.grid.column_half_width) < 1e-12) {
      EXPECT_GT(rx[k], 0.0) << k;
    }
  }

  // Released at w = 0 ... 0.2 with no column behind the face: the reactions alone keep the face in place
  // while w is 0 (cycle 1 is the hold; blend at cycle 2 has w = 1 / release_cycles, so use the reactions as
  // they are: the w = 0 blend).
  std::vector<double> fx, fy;
  const std::vector<double> none;
  support.blend(1, none, none, fx, fy);
  EXPECT_EQ(fx, rx);
  for (int k = 0; k < 200; ++k) {
    fdm::add_interface_forces(m, map.load_nodes(), fx, fy);
    fdm::step_coupled(m, dt);
  }
  double largest = 0.0;
  for (auto n : map.load_nodes()) {
    largest = std::max({largest, std::abs(m.nodes.ux[static_cast<std::size_t>(n)]),
                        std::abs(m.nodes.uy[static_cast<std::size_t>(n)])});
  }
  EXPECT_LT(largest, 1e-9) << "the supported face moved";

  // The blend: halfway through the release.
  const std::vector<double> dem(rx.size(), 1.0), zero(rx.size(), 0.0);
  support.blend(1 + 500, dem, zero, fx, fy);
  for (std::size_t k = 0; k < rx.size(); ++k) EXPECT_NEAR(fx[k], 0.5 * rx[k] + 0.5, 1e-12 * (1 + std::abs(rx[k])));
  EXPECT_TRUE(support.releasing(1001));
  EXPECT_FALSE(support.releasing(1002));
}

TEST(bore_support, without_release_cycles_there_is_none) {
  BoreSupport support({1, 2, 3}, 0);
  EXPECT_FALSE(support.active());
  EXPECT_FALSE(support.holding(1));
  EXPECT_FALSE(support.releasing(2));
}

}  // namespace
}  // namespace demfdm::fdm_coupled
