#include "demfdm/fdm/grid.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "demfdm/fdm/triangle_kinematics.hpp"

namespace demfdm::fdm {

Grid make_grid(std::vector<double> x, std::vector<double> y, std::vector<std::int32_t> zone_nodes) {
  Grid grid{std::move(x), std::move(y), std::move(zone_nodes)};
  validate_grid(grid);
  return grid;
}

namespace {
// 6 significant digits: std::to_string's fixed 6 decimals print a folded small zone's area as -0.000000.
std::string six_digits(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}
}  // namespace

void validate_grid(const Grid& grid) {
  if (grid.x.size() != grid.y.size()) {
    throw std::invalid_argument("grid: " + std::to_string(grid.x.size()) + " x coordinates but " +
                                std::to_string(grid.y.size()) + " y coordinates");
  }
  if (grid.zone_nodes.size() % 4 != 0) {
    throw std::invalid_argument("grid: zone node list length " + std::to_string(grid.zone_nodes.size()) +
                                " is not a multiple of 4");
  }
  if (grid.x.size() > static_cast<std::size_t>(INT32_MAX) || grid.zone_nodes.empty()) {
    throw std::invalid_argument("grid: needs 1 to 2^31-1 nodes and at least one zone");
  }
  const std::int32_t n = grid.node_count();
  for (std::int32_t i = 0; i < n; ++i) {
    if (!std::isfinite(grid.x[i]) || !std::isfinite(grid.y[i])) {
      throw std::invalid_argument("grid: node " + std::to_string(i) + " has a non-finite coordinate");
    }
  }
  const std::int32_t nz = grid.zone_count();
  for (std::int32_t z = 0; z < nz; ++z) {
    const std::int32_t* zn = &grid.zone_nodes[4 * static_cast<std::size_t>(z)];
    for (int k = 0; k < 4; ++k) {
      if (zn[k] < 0 || zn[k] >= n) {
        throw std::invalid_argument("grid: zone " + std::to_string(z) + " uses node id " + std::to_string(zn[k]) +
                                    " outside 0.." + std::to_string(n - 1));
      }
      for (int m = 0; m < k; ++m) {
        if (zn[m] == zn[k]) {
          throw std::invalid_argument("grid: zone " + std::to_string(z) + " uses node " + std::to_string(zn[k]) +
                                      " twice");
        }
      }
    }
    for (int t = 0; t < 4; ++t) {
      const auto& tri = kZoneTriangles[t];
      const double twice_area = twice_triangle_area(grid.x[zn[tri[0]]], grid.y[zn[tri[0]]], grid.x[zn[tri[1]]],
                                                    grid.y[zn[tri[1]]], grid.x[zn[tri[2]]], grid.y[zn[tri[2]]]);
      if (!(twice_area > 0.0)) {
        throw std::invalid_argument("grid: zone " + std::to_string(z) + " sub-triangle " + std::to_string(t) +
                                    " has area " + six_digits(0.5 * twice_area) +
                                    " m^2 <= 0 (nodes must be counter-clockwise and the zone convex)");
      }
    }
  }
}

double zone_area(const Grid& grid, std::int32_t zone) {
  const std::int32_t* zn = &grid.zone_nodes[4 * static_cast<std::size_t>(zone)];
  double twice = 0.0;
  for (int k = 0; k < 4; ++k) {
    const std::int32_t a = zn[k];
    const std::int32_t b = zn[(k + 1) % 4];
    twice += grid.x[a] * grid.y[b] - grid.x[b] * grid.y[a];
  }
  return 0.5 * twice;
}

void zone_center(const Grid& grid, std::int32_t zone, double& cx, double& cy) {
  const std::int32_t* zn = &grid.zone_nodes[4 * static_cast<std::size_t>(zone)];
  cx = 0.25 * (grid.x[zn[0]] + grid.x[zn[1]] + grid.x[zn[2]] + grid.x[zn[3]]);
  cy = 0.25 * (grid.y[zn[0]] + grid.y[zn[1]] + grid.y[zn[2]] + grid.y[zn[3]]);
}

}  // namespace demfdm::fdm
