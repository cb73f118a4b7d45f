#pragma once
#include <cstdint>
#include <vector>

#include "demfdm/fdm/grid.hpp"
#include "demfdm/fdm/grid_generation.hpp"

namespace demfdm::fdm::test {

// Deterministic pseudo-random numbers in [-1, 1) (64-bit LCG, Knuth's MMIX constants).
class Lcg {
 public:
  explicit Lcg(std::uint64_t seed) : state_(seed) {}
  double next() {
    state_ = state_ * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state_ >> 11) * (2.0 / 9007199254740992.0) - 1.0;
  }

 private:
  std::uint64_t state_;
};

// A rectangular grid whose interior nodes are moved by up to `fraction` of the local zone size, so every zone
// is a general convex quadrilateral.
inline Grid distorted_grid(double width, double height, std::int32_t nx, std::int32_t ny, double fraction,
                           std::uint64_t seed) {
  Grid g = make_rectangular_grid(graded_lines(0.0, width, nx, 1.0), graded_lines(0.0, height, ny, 1.0));
  Lcg rng(seed);
  const double hx = width / nx;
  const double hy = height / ny;
  for (std::int32_t j = 1; j < ny; ++j) {
    for (std::int32_t i = 1; i < nx; ++i) {
      const std::int32_t id = j * (nx + 1) + i;
      g.x[id] += fraction * hx * rng.next();
      g.y[id] += fraction * hy * rng.next();
    }
  }
  validate_grid(g);
  return g;
}

// The zones of a unit cell's grid left (column) and right (soil) of x = b, by their centroids.
struct CellZones {
  std::vector<std::int32_t> column, soil;
};
inline CellZones split_cell_zones(const Grid& grid, double b) {
  CellZones zones;
  for (std::int32_t z = 0; z < grid.zone_count(); ++z) {
    double cx = 0.0, cy = 0.0;
    zone_center(grid, z, cx, cy);
    (cx < b ? zones.column : zones.soil).push_back(z);
  }
  return zones;
}

}  // namespace demfdm::fdm::test
