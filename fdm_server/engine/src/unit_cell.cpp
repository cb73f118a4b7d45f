#include "demfdm/fdm/unit_cell.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "demfdm/fdm/boundary_conditions.hpp"
#include "demfdm/fdm/grid_distortion.hpp"
#include "demfdm/fdm/grid_generation.hpp"

namespace demfdm::fdm {

namespace {

// The treated cell's lines and node lists. with_column_zones: the bore is filled with zones (a continuum column
// in the same grid): zones_under_column across it whatever the column's length, the symmetry axis x = 0 a
// boundary over the whole height, and the interface only the column side (no segments: nothing is exchanged).
UnitCellMesh make_cell_mesh(const UnitCellGeometry& g, bool with_column_zones) {
  const double b = g.column_half_width, B = g.cell_half_width, H = g.height, L = g.column_length;
  if (!(b > 0.0) || !(B > b) || !(H > 0.0) || !(L > 0.0) || !std::isfinite(B) || !std::isfinite(H) ||
      !std::isfinite(L)) {
    throw std::invalid_argument("unit cell: needs 0 < column half width < cell half width, height > 0, column length > 0");
  }
  for (std::int32_t n : {g.zones_across, g.zones_along_column, g.zones_below_tip, g.zones_under_column}) {
    if (n < 1 || n > 10000) throw std::invalid_argument("unit cell: zone counts must be within 1..10000");
  }
  const bool floating = L < H;
  const double tip = floating ? H - L : 0.0;
  const bool lines_under_column = floating || with_column_zones;
  const std::int32_t nu = lines_under_column ? g.zones_under_column : 0;
  std::vector<double> x_lines = graded_lines(b, B, g.zones_across, g.across_ratio);
  if (lines_under_column) x_lines = join_lines(graded_lines(0.0, b, nu, 1.0), x_lines);
  // Along the column from the top down: graded_lines runs upward, so reverse the ratio.
  std::vector<double> y_lines = graded_lines(tip, H, g.zones_along_column, 1.0 / g.along_ratio);
  const std::int32_t nb = floating ? g.zones_below_tip : 0;
  if (floating) y_lines = join_lines(graded_lines(0.0, tip, nb, 1.0), y_lines);
  UnitCellMesh mesh;
  mesh.grid = make_structured_grid(x_lines, y_lines, [&](std::int32_t i, std::int32_t j) {
    return with_column_zones || i >= nu || j < nb;
  });
  const Grid& grid = mesh.grid;
  const double tol = 1e-9 * B;
  // Column side, top down: the nodes on x = b, found in one pass over the grid, then row by row (a pass over
  // the whole grid per row made the set-up quadratic: 2000 x 4000 zones took minutes before connecting).
  const std::vector<std::int32_t> on_side = nodes_where(grid, [&](double x, double) { return std::abs(x - b) <= tol; });
  for (std::size_t j = y_lines.size(); j-- > static_cast<std::size_t>(nb);) {
    for (std::int32_t id : on_side) {
      if (std::abs(grid.y[id] - y_lines[j]) <= tol) mesh.interface_nodes.push_back(id);
    }
  }
  const std::size_t side_count = mesh.interface_nodes.size();
  if (floating && !with_column_zones) {
    const std::vector<std::int32_t> at_tip = nodes_where(grid, [&](double, double y) { return std::abs(y - tip) <= tol; });
    for (std::size_t i = static_cast<std::size_t>(nu); i-- > 0;) {
      for (std::int32_t id : at_tip) {
        if (std::abs(grid.x[id] - x_lines[i]) <= tol) mesh.interface_nodes.push_back(id);
      }
    }
  }
  for (std::size_t k = 0; !with_column_zones && k + 1 < mesh.interface_nodes.size(); ++k) {
    mesh.segments.push_back({mesh.interface_nodes[k], mesh.interface_nodes[k + 1],
                             k + 1 < side_count ? SegmentKind::column_side : SegmentKind::column_base});
  }
  mesh.top_nodes = nodes_at_y(grid, H, tol);
  mesh.base_nodes = nodes_at_y(grid, 0.0, tol);
  mesh.outer_nodes = nodes_at_x(grid, B, tol);
  if (lines_under_column) mesh.axis_nodes = nodes_at_x(grid, 0.0, tol);
  // Last, so the node lists above are found on the regular lines (their nodes do not move).
  if (g.distortion != 0.0) {
    distort_interior_nodes(mesh.grid, g.distortion, g.distortion_seed);
    validate_grid(mesh.grid);
  }
  return mesh;
}

}  // namespace

UnitCellMesh make_unit_cell_mesh(const UnitCellGeometry& g) { return make_cell_mesh(g, false); }

UnitCellMesh make_continuum_column_mesh(const UnitCellGeometry& g) { return make_cell_mesh(g, true); }

std::vector<std::int32_t> column_zones(const Grid& grid, const UnitCellGeometry& g) {
  const double tip = std::max(0.0, g.height - g.column_length);
  std::vector<std::int32_t> zones;
  for (std::int32_t z = 0; z < grid.zone_count(); ++z) {
    double cx = 0.0, cy = 0.0;
    zone_center(grid, z, cx, cy);
    if (cx < g.column_half_width && cy > tip) zones.push_back(z);
  }
  return zones;
}

void apply_unit_cell_boundaries(FdmModel& model, const UnitCellMesh& mesh, double footing_velocity) {
  fix_nodes(model, mesh.base_nodes, fixity::y);
  fix_nodes(model, mesh.outer_nodes, fixity::x);
  if (!mesh.axis_nodes.empty()) fix_nodes(model, mesh.axis_nodes, fixity::x);
  prescribe_velocity(model, mesh.top_nodes, fixity::y, 0.0, footing_velocity);
}

UnitCellMesh make_untreated_cell_mesh(const UnitCellGeometry& g) {
  // The whole cell is one block; the x = 0 edge is the cell's symmetry axis. Its vertical lines are the treated
  // cell's (zones_under_column across the column's width b, zones_across graded from b to B), so the untreated
  // reference is meshed as the treated cell is and a column-only footing's edge x = b is a grid line.
  // Without a column width (b = 0) the zones_across + zones_under_column lines are uniform.
  UnitCellMesh mesh;
  if (!(g.column_half_width >= 0.0) || !(g.cell_half_width > g.column_half_width)) {
    throw std::invalid_argument("untreated cell: needs 0 <= column half width < cell half width");
  }
  const auto x = g.column_half_width > 0.0
                     ? join_lines(graded_lines(0.0, g.column_half_width, g.zones_under_column, 1.0),
                                  graded_lines(g.column_half_width, g.cell_half_width, g.zones_across, g.across_ratio))
                     : graded_lines(0.0, g.cell_half_width, g.zones_across + g.zones_under_column, 1.0);
  const auto y = graded_lines(0.0, g.height, g.zones_along_column, 1.0 / g.along_ratio);  // finest at the top
  mesh.grid = make_rectangular_grid(x, y);
  mesh.top_nodes = nodes_at_y(mesh.grid, g.height);
  mesh.base_nodes = nodes_at_y(mesh.grid, 0.0);
  mesh.outer_nodes = nodes_at_x(mesh.grid, g.cell_half_width);
  mesh.axis_nodes = nodes_at_x(mesh.grid, 0.0);
  if (g.distortion != 0.0) {
    distort_interior_nodes(mesh.grid, g.distortion, g.distortion_seed);
    validate_grid(mesh.grid);
  }
  return mesh;
}

}  // namespace demfdm::fdm
