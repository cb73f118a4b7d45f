#pragma once
#include <cstdint>
#include <vector>

#include "demfdm/fdm/grid.hpp"
#include "demfdm/fdm/model.hpp"

namespace demfdm::fdm {

// Geometry of the plane-strain unit cell's clay around a column of half width b (symmetry at x = 0). The clay
// occupies b <= x <= B, 0 <= y <= H; for a floating column (column_length < height) it also fills
// 0 <= x <= b below the column tip, 0 <= y <= H - L.
struct UnitCellGeometry {
  double column_half_width = 0.0;  // b (m)
  double cell_half_width = 0.0;    // B (m)
  double height = 0.0;             // H (m)
  double column_length = 0.0;      // L (m); L >= H: end-bearing column
  std::int32_t zones_across = 20;        // between x = b and x = B
  double across_ratio = 1.1;             // size ratio of consecutive zones from the column outward (> 1 refines at the column)
  std::int32_t zones_along_column = 40;  // over the column length
  double along_ratio = 1.0;              // from the top down
  std::int32_t zones_below_tip = 10;     // floating column: between y = 0 and the tip
  std::int32_t zones_under_column = 4;   // floating column: between x = 0 and x = b below the tip
  double distortion = 0.0;            // interior nodes moved by up to this fraction of the local zone size; 0: regular
  std::uint64_t distortion_seed = 1;  // seed of those offsets (distort_interior_nodes, grid_distortion.hpp)
};

enum class SegmentKind : std::uint8_t { column_side = 0, column_base = 1 };

// A boundary segment between consecutive interface nodes.
struct InterfaceSegment {
  std::int32_t node_a = 0;
  std::int32_t node_b = 0;
  SegmentKind kind = SegmentKind::column_side;
};

struct UnitCellMesh {
  Grid grid;
  // Clay nodes touching the column, ordered along the boundary: from the top of the column side (b, H) down to
  // the tip (b, H - L), then (floating column) along the base to the axis (0, H - L).
  std::vector<std::int32_t> interface_nodes;
  std::vector<InterfaceSegment> segments;  // (interface_nodes[k], interface_nodes[k+1])
  std::vector<std::int32_t> top_nodes;     // y = H (under the footing)
  std::vector<std::int32_t> base_nodes;    // y = 0
  std::vector<std::int32_t> outer_nodes;   // x = B
  std::vector<std::int32_t> axis_nodes;    // x = 0 (floating column only)
};

// Throws std::invalid_argument unless 0 < b < B, H > 0, L > 0, the zone counts are within 1..10000 and
// 0 <= distortion < 1, or when the distortion folds a zone (validate_grid's message). With a distortion only
// interior nodes move: the interface, the footing, the base and the outer wall keep their lines.
UnitCellMesh make_unit_cell_mesh(const UnitCellGeometry& geometry);

// The cell of make_unit_cell_mesh with its bore filled by zones: a continuum column in the same grid as the clay
// (zones_under_column across 0 <= x <= b over the whole height, the symmetry axis x = 0 in axis_nodes).
// interface_nodes lists the column side x = b from the top down to the tip (where the column meets the clay: the
// bulging is measured there); there are no segments. Throws as make_unit_cell_mesh.
UnitCellMesh make_continuum_column_mesh(const UnitCellGeometry& geometry);

// The zones of such a grid inside the column (centroid at x < b, above the tip).
std::vector<std::int32_t> column_zones(const Grid& grid, const UnitCellGeometry& geometry);

// The untreated cell's grid (no column): one block over 0 <= x <= B with zones_across + zones_under_column
// zones across and zones_along_column along; distorted like the treated one (geometry.distortion).
UnitCellMesh make_untreated_cell_mesh(const UnitCellGeometry& geometry);

// Standard cell boundaries: smooth rigid base (vy = 0), smooth rigid outer wall (vx = 0 at x = B), symmetry
// below a floating column (vx = 0 at x = 0), and the smooth rigid footing over the clay's top moving at
// footing_velocity (vy, negative = settling; vx free). Interface nodes other than the top one stay free:
// they move by the forces the column applies.
void apply_unit_cell_boundaries(FdmModel& model, const UnitCellMesh& mesh, double footing_velocity);

}  // namespace demfdm::fdm
