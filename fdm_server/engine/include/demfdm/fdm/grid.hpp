#pragma once
#include <cstdint>
#include <vector>

namespace demfdm::fdm {

// A 2D grid of quadrilateral zones. Node and zone ids are their indices in these arrays. Each zone lists its
// four nodes counter-clockwise (zone_nodes[4 z + k], k = 0..3), which the mixed discretization relies on: every
// one of its four sub-triangles must then have a positive area.
struct Grid {
  std::vector<double> x;                 // node x coordinates (m)
  std::vector<double> y;                 // node y coordinates (m)
  std::vector<std::int32_t> zone_nodes;  // 4 node ids per zone, counter-clockwise

  std::int32_t node_count() const { return static_cast<std::int32_t>(x.size()); }
  std::int32_t zone_count() const { return static_cast<std::int32_t>(zone_nodes.size() / 4); }
};

// Builds a grid from arbitrary node coordinates and zone connectivity (distorted grids for tests, imported
// meshes) and validates it.
Grid make_grid(std::vector<double> x, std::vector<double> y, std::vector<std::int32_t> zone_nodes);

// Throws std::invalid_argument naming the first offending node or zone: sizes that disagree, non-finite
// coordinates, node ids out of range, a zone using one node twice, or a sub-triangle with area <= 0
// (clockwise or non-convex zone).
void validate_grid(const Grid& grid);

// Area of zone z (m^2), from the shoelace formula over its four nodes.
double zone_area(const Grid& grid, std::int32_t zone);

// Centroid of the four node positions of zone z.
void zone_center(const Grid& grid, std::int32_t zone, double& cx, double& cy);

}  // namespace demfdm::fdm
