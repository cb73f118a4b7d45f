// Grid distortion (distort_interior_nodes) and the distorted unit-cell grid: boundary and interface nodes keep
// their places, interior nodes move by at most the given fraction of their local zone size, the offsets are
// deterministic, and a distortion that folds a zone is refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "demfdm/fdm/grid_distortion.hpp"
#include "demfdm/fdm/grid_generation.hpp"
#include "demfdm/fdm/unit_cell.hpp"
#include "test_support.hpp"

namespace demfdm::fdm {
namespace {

UnitCellGeometry floating_cell(double distortion, std::uint64_t seed) {
  return {.column_half_width = 0.05, .cell_half_width = 0.15, .height = 0.4, .column_length = 0.3,
          .zones_across = 8, .across_ratio = 1.1, .zones_along_column = 12, .zones_below_tip = 4,
          .zones_under_column = 3, .distortion = distortion, .distortion_seed = seed};
}

// Distance from v to its nearer neighbour among the sorted distinct values of `lines`.
double local_size(const std::vector<double>& lines, double v) {
  const auto it = std::lower_bound(lines.begin(), lines.end(), v);
  double h = INFINITY;
  if (it != lines.begin()) h = std::min(h, v - *(it - 1));
  if (it + 1 != lines.end()) h = std::min(h, *(it + 1) - v);
  return h;
}

std::vector<double> distinct(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

TEST(grid_distortion, unit_cell_moves_only_interior_nodes_within_the_fraction) {
  constexpr double fraction = 0.2;
  const UnitCellMesh regular = make_unit_cell_mesh(floating_cell(0.0, 1));
  const UnitCellMesh distorted = make_unit_cell_mesh(floating_cell(fraction, 3));
  ASSERT_EQ(regular.grid.node_count(), distorted.grid.node_count());
  EXPECT_EQ(regular.grid.zone_nodes, distorted.grid.zone_nodes);
  EXPECT_EQ(regular.interface_nodes, distorted.interface_nodes);
  std::vector<std::uint8_t> held(static_cast<std::size_t>(regular.grid.node_count()), 0);
  for (const auto* list : {&regular.interface_nodes, &regular.top_nodes, &regular.base_nodes, &regular.outer_nodes,
                           &regular.axis_nodes}) {
    for (std::int32_t i : *list) held[i] = 1;
  }
  const std::vector<double> xs = distinct(regular.grid.x);
  const std::vector<double> ys = distinct(regular.grid.y);
  double largest = 0.0;
  int moved = 0, interior = 0;
  for (std::int32_t i = 0; i < regular.grid.node_count(); ++i) {
    const double dx = distorted.grid.x[i] - regular.grid.x[i];
    const double dy = distorted.grid.y[i] - regular.grid.y[i];
    if (held[i]) {
      // Bit for bit: the interface, footing, base, outer wall and axis stay on their lines.
      EXPECT_EQ(dx, 0.0) << "boundary node " << i;
      EXPECT_EQ(dy, 0.0) << "boundary node " << i;
      continue;
    }
    ++interior;
    const double hx = local_size(xs, regular.grid.x[i]);
    const double hy = local_size(ys, regular.grid.y[i]);
    EXPECT_LE(std::abs(dx), fraction * hx * (1.0 + 1e-12)) << "node " << i;
    EXPECT_LE(std::abs(dy), fraction * hy * (1.0 + 1e-12)) << "node " << i;
    largest = std::max({largest, std::abs(dx) / hx, std::abs(dy) / hy});
    if (dx != 0.0 && dy != 0.0) ++moved;
  }
  // The grid has interior nodes, every one of them moved, and the offsets use most of the allowed range.
  EXPECT_GT(interior, 50);
  EXPECT_EQ(moved, interior);
  EXPECT_GT(largest, 0.8 * fraction);
  EXPECT_NO_THROW(validate_grid(distorted.grid));
}

TEST(grid_distortion, same_seed_same_grid_other_seed_other_grid) {
  const Grid a = make_unit_cell_mesh(floating_cell(0.15, 5)).grid;
  const Grid b = make_unit_cell_mesh(floating_cell(0.15, 5)).grid;
  const Grid c = make_unit_cell_mesh(floating_cell(0.15, 6)).grid;
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_NE(a.x, c.x);
  EXPECT_NE(a.y, c.y);
}

TEST(grid_distortion, zero_keeps_the_regular_grid_and_bad_fractions_throw) {
  const UnitCellMesh regular = make_unit_cell_mesh(floating_cell(0.0, 1));
  Grid g = regular.grid;
  distort_interior_nodes(g, 0.0, 9);
  EXPECT_EQ(g.x, regular.grid.x);
  EXPECT_EQ(g.y, regular.grid.y);
  for (double bad : {-0.1, 1.0, std::nan("")}) EXPECT_THROW(distort_interior_nodes(g, bad, 1), std::invalid_argument) << bad;
}

TEST(grid_distortion, rectangular_grid_matches_the_patch_test_distortion) {
  // The patch test's grid (test_support.hpp) moves node (i, j) by fraction * (width / nx, height / ny) * r with
  // the same generator: the same offsets up to the rounding of the graded lines.
  Grid g = make_rectangular_grid(graded_lines(0.0, 2.0, 6, 1.0), graded_lines(0.0, 1.5, 5, 1.0));
  distort_interior_nodes(g, 0.3, 7);
  const Grid expected = test::distorted_grid(2.0, 1.5, 6, 5, 0.3, 7);
  ASSERT_EQ(g.node_count(), expected.node_count());
  for (std::int32_t i = 0; i < g.node_count(); ++i) {
    EXPECT_NEAR(g.x[i], expected.x[i], 1e-15) << i;
    EXPECT_NEAR(g.y[i], expected.y[i], 1e-15) << i;
  }
}

TEST(grid_distortion, a_distortion_that_folds_a_zone_is_refused) {
  // On a uniform grid two nodes of a zone moved toward each other across its diagonal fold a sub-triangle
  // from fraction 0.25 on; among a few seeds at 0.45 some fold, and the mesh builder refuses them. Far below
  // 0.25 no seed folds.
  int refused = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    try {
      (void)make_unit_cell_mesh(floating_cell(0.45, seed));
    } catch (const std::invalid_argument& e) {
      ++refused;
      EXPECT_NE(std::string(e.what()).find("area"), std::string::npos) << e.what();
    }
    EXPECT_NO_THROW((void)make_unit_cell_mesh(floating_cell(0.1, seed))) << "seed " << seed;
  }
  EXPECT_GT(refused, 0);
}

}  // namespace
}  // namespace demfdm::fdm
