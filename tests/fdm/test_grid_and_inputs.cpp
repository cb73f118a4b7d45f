// Grid generation and input validation: bad input gives a clear error, never a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "demfdm/fdm/boundary_conditions.hpp"
#include "demfdm/fdm/grid_generation.hpp"
#include "demfdm/fdm/measurement.hpp"
#include "demfdm/fdm/model.hpp"
#include "demfdm/fdm/solver.hpp"

namespace demfdm::fdm {
namespace {

TEST(grid, graded_lines_follow_the_geometric_ratio_and_hit_the_end) {
  const auto lines = graded_lines(0.05, 0.15, 10, 1.2);
  ASSERT_EQ(lines.size(), 11u);
  EXPECT_DOUBLE_EQ(lines.front(), 0.05);
  EXPECT_DOUBLE_EQ(lines.back(), 0.15);
  for (std::size_t k = 2; k < lines.size(); ++k) {
    EXPECT_NEAR((lines[k] - lines[k - 1]) / (lines[k - 1] - lines[k - 2]), 1.2, 1e-9);
  }
  EXPECT_THROW(graded_lines(0.0, 1.0, 0, 1.0), std::invalid_argument);
  EXPECT_THROW(graded_lines(0.0, 1.0, 5, -1.0), std::invalid_argument);
  EXPECT_THROW(graded_lines(1.0, 1.0, 5, 1.0), std::invalid_argument);
}

TEST(grid, quarter_annulus_has_exact_axis_nodes_and_total_area) {
  const Grid g = make_quarter_annulus(graded_lines(1.0, 3.0, 8, 1.1), 12);
  EXPECT_EQ(g.zone_count(), 96);
  double area = 0.0;
  for (std::int32_t z = 0; z < g.zone_count(); ++z) area += zone_area(g, z);
  // Chords cut the arcs: the polygonal area is below pi (b^2 - a^2) / 4 by O((pi / 24)^2).
  const double exact = 0.25 * std::numbers::pi * (9.0 - 1.0);
  EXPECT_NEAR(area / exact, 1.0, 0.01);
  EXPECT_LT(area, exact);
  EXPECT_EQ(nodes_at_x(g, 0.0).size(), 9u);
  EXPECT_EQ(nodes_at_y(g, 0.0).size(), 9u);
}

TEST(grid, invalid_grids_are_rejected_with_the_offending_zone) {
  // Clockwise zone.
  EXPECT_THROW(make_grid({0, 1, 1, 0}, {0, 0, 1, 1}, {0, 3, 2, 1}), std::invalid_argument);
  // Node id out of range.
  try {
    make_grid({0, 1, 1, 0}, {0, 0, 1, 1}, {0, 1, 2, 7});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("zone 0 uses node id 7"), std::string::npos) << e.what();
  }
  // Repeated node, non-finite coordinate, mismatched arrays, non-convex (re-entrant) zone.
  EXPECT_THROW(make_grid({0, 1, 1, 0}, {0, 0, 1, 1}, {0, 1, 1, 3}), std::invalid_argument);
  EXPECT_THROW(make_grid({0, 1, NAN, 0}, {0, 0, 1, 1}, {0, 1, 2, 3}), std::invalid_argument);
  EXPECT_THROW(make_grid({0, 1, 1}, {0, 0, 1, 1}, {0, 1, 2, 3}), std::invalid_argument);
  EXPECT_THROW(make_grid({0, 2, 0.3, 0}, {0, 0, 0.3, 2}, {0, 1, 2, 3}), std::invalid_argument);
  // A node that belongs to no zone cannot be given a mass.
  EXPECT_THROW(make_model(make_grid({0, 1, 1, 0, 5}, {0, 0, 1, 1, 5}, {0, 1, 2, 3})), std::invalid_argument);
}

TEST(model, stepping_without_materials_and_bad_properties_are_errors) {
  FdmModel m = make_model(make_rectangular_grid(graded_lines(0, 1, 2, 1), graded_lines(0, 1, 2, 1)));
  EXPECT_THROW(step(m), std::logic_error);
  EXPECT_THROW(assign_elastic(m, {0}, {-1.0, 1.0}, 1000.0), std::invalid_argument);
  EXPECT_THROW(assign_elastic(m, {9}, {1.0, 1.0}, 1000.0), std::invalid_argument);
  EXPECT_THROW(assign_mohr_coulomb(m, {0}, {1e7, 1e6, 1e3, 0.5, 0.6, 0.0}, 1000.0), std::invalid_argument);  // psi > phi
  EXPECT_THROW(assign_cam_clay(m, {0}, {0.1, 0.2, 1.0, 0.3, 1.0}, 1000.0), std::invalid_argument);  // kappa > lambda
  EXPECT_THROW(prescribe_velocity(m, {0}, fixity::x, NAN, 0.0), std::invalid_argument);
  EXPECT_THROW(add_coupling_force(m, 99, 1.0, 0.0), std::invalid_argument);
}

TEST(history, recorder_samples_every_interval) {
  FdmModel m = make_model(make_rectangular_grid(graded_lines(0, 1, 2, 1), graded_lines(0, 1, 2, 1)));
  assign_elastic(m, all_zones(m), {1e7, 5e6}, 1000.0);
  fix_nodes(m, nodes_at_y(m.grid, 0.0), fixity::both);
  add_nodal_load(m, 8, 0.0, -10.0);
  HistoryRecorder h(5);
  h.add("uy_top", [](const FdmModel& model) { return model.nodes.uy[8]; });
  for (int k = 0; k < 23; ++k) {
    step(m);
    h.maybe_record(m);
  }
  ASSERT_EQ(h.rows(), 4u);
  EXPECT_EQ(h.cycles()[0], 5);
  EXPECT_EQ(h.cycles()[3], 20);
  EXPECT_LT(h.values()[3], 0.0);  // the loaded node moved down
  EXPECT_THROW(HistoryRecorder(0), std::invalid_argument);
}

}  // namespace
}  // namespace demfdm::fdm
