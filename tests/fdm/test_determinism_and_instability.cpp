// Determinism (same inputs give bitwise-identical states) and instability detection (InstabilityError names
// the cycle, the entity and the quantity).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "demfdm/core/instability_error.hpp"
#include "demfdm/fdm/boundary_conditions.hpp"
#include "demfdm/fdm/grid_generation.hpp"
#include "demfdm/fdm/solver.hpp"
#include "prandtl_case.hpp"

namespace demfdm::fdm {
namespace {

template <class T>
bool bitwise_equal(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

FdmModel pushed_prandtl(StrainMode mode) {
  std::vector<std::int32_t> footing;
  FdmModel m = test::prandtl_model(1, footing);
  m.settings.strain_mode = mode;
  prescribe_velocity(m, footing, fixity::y, 0.0, -2e-5);
  step_cycles(m, 2500);
  return m;
}

TEST(determinism, two_runs_are_bitwise_identical) {
  for (StrainMode mode : {StrainMode::small, StrainMode::large}) {
    const FdmModel a = pushed_prandtl(mode);
    const FdmModel b = pushed_prandtl(mode);
    EXPECT_TRUE(bitwise_equal(a.nodes.x, b.nodes.x));
    EXPECT_TRUE(bitwise_equal(a.nodes.vx, b.nodes.vx));
    EXPECT_TRUE(bitwise_equal(a.nodes.uy, b.nodes.uy));
    EXPECT_TRUE(bitwise_equal(a.nodes.fy, b.nodes.fy));
    EXPECT_TRUE(bitwise_equal(a.zones.sxx, b.zones.sxx));
    EXPECT_TRUE(bitwise_equal(a.zones.sxy, b.zones.sxy));
    EXPECT_TRUE(bitwise_equal(a.zones.plastic, b.zones.plastic));
    // The push did plastify the clay, so the comparison covers the plastic branch.
    int plastic = 0;
    for (auto f : a.zones.plastic) plastic += f != 0;
    EXPECT_GT(plastic, 10);
  }
}

FdmModel small_block() {
  FdmModel m = make_model(make_rectangular_grid(graded_lines(0.0, 1.0, 4, 1.0), graded_lines(0.0, 1.0, 4, 1.0)));
  assign_elastic(m, all_zones(m), {1.0e7, 5.0e6}, 2000.0);
  fix_nodes(m, nodes_at_y(m.grid, 0.0), fixity::both);
  return m;
}

TEST(instability, non_finite_stress_is_reported_with_cycle_node_and_quantity) {
  FdmModel m = small_block();
  step_cycles(m, 3);
  m.zones.sxx[4 * 10 + 1] = NAN;
  try {
    step(m);
    FAIL() << "no exception";
  } catch (const InstabilityError& e) {
    EXPECT_EQ(e.cycle(), 4u);  // the fourth cycle is the one that failed
    EXPECT_EQ(e.entity_kind(), "node");
    EXPECT_EQ(e.quantity(), "velocity");
    EXPECT_NE(std::string(e.what()).find("instability at cycle 4: node"), std::string::npos) << e.what();
  }
}

TEST(instability, inverted_zone_is_reported_in_large_strain) {
  FdmModel m = small_block();
  m.settings.strain_mode = StrainMode::large;
  // Drive the top-right node of zone 15 (node 24) toward and past the zone's opposite corner.
  prescribe_velocity(m, {24}, fixity::both, -0.02, -0.02);
  try {
    step_cycles(m, 100);
    FAIL() << "no exception";
  } catch (const InstabilityError& e) {
    EXPECT_EQ(e.entity_kind(), "zone");
    EXPECT_EQ(e.entity_index(), std::optional<std::uint64_t>(15));
    EXPECT_EQ(e.quantity(), "area");
    EXPECT_LE(e.value(), 0.0);
    EXPECT_GT(e.cycle(), 5u);
    EXPECT_NE(std::string(e.what()).find("zone 15 area -"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("m^2 <= 0 (inverted)"), std::string::npos) << e.what();
    std::printf("detected: %s\n", e.what());
  }
}

TEST(instability, dynamic_step_above_critical_is_detected) {
  FdmModel m = small_block();
  m.settings.time_step_mode = TimeStepMode::dynamic;
  m.settings.local_damping = 0.0;
  m.settings.dynamic_safety = 4.0;  // four times the stable step
  add_nodal_load(m, 24, 1.0, 0.0);
  try {
    solve(m, {.ratio_limit = 1e-12, .max_cycles = 100000});
    FAIL() << "no exception";
  } catch (const InstabilityError& e) {
    EXPECT_LT(e.cycle(), 5000u);
    std::printf("detected: %s\n", e.what());
  }
}

TEST(instability, stable_dynamic_step_runs_clean) {
  FdmModel m = small_block();
  m.settings.time_step_mode = TimeStepMode::dynamic;
  m.settings.local_damping = 0.0;
  add_nodal_load(m, 24, 1.0, 0.0);
  EXPECT_NO_THROW(step_cycles(m, 5000));
  EXPECT_GT(m.time_step, 0.0);
  EXPECT_LE(m.time_step, 0.5 * critical_time_step(m) * (1.0 + 1e-12));
}

}  // namespace
}  // namespace demfdm::fdm
