#include "demfdm/fdm/grid_distortion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

namespace demfdm::fdm {

void distort_interior_nodes(Grid& grid, double fraction, std::uint64_t seed) {
  if (!(fraction >= 0.0 && fraction < 1.0)) {
    throw std::invalid_argument("grid distortion: fraction must be within [0, 1)");
  }
  const std::int32_t nodes = grid.node_count();
  const std::int32_t zones = grid.zone_count();
  // Every zone edge once per zone that uses it, as (smaller id, larger id); sorted, an edge seen once is on
  // the boundary.
  std::vector<std::pair<std::int32_t, std::int32_t>> edges;
  edges.reserve(4 * static_cast<std::size_t>(zones));
  for (std::int32_t z = 0; z < zones; ++z) {
    const std::int32_t* zn = &grid.zone_nodes[4 * static_cast<std::size_t>(z)];
    for (int k = 0; k < 4; ++k) edges.emplace_back(std::minmax(zn[k], zn[(k + 1) % 4]));
  }
  std::sort(edges.begin(), edges.end());
  std::vector<std::uint8_t> on_boundary(static_cast<std::size_t>(nodes), 0);
  constexpr double kNone = std::numeric_limits<double>::infinity();
  std::vector<double> size_x(static_cast<std::size_t>(nodes), kNone);
  std::vector<double> size_y(static_cast<std::size_t>(nodes), kNone);
  for (std::size_t e = 0; e < edges.size();) {
    std::size_t next = e + 1;
    while (next < edges.size() && edges[next] == edges[e]) ++next;
    const auto [a, b] = edges[e];
    if (next - e == 1) on_boundary[a] = on_boundary[b] = 1;
    const double dx = std::abs(grid.x[b] - grid.x[a]);
    const double dy = std::abs(grid.y[b] - grid.y[a]);
    std::vector<double>& size = dx >= dy ? size_x : size_y;
    const double length = dx >= dy ? dx : dy;
    size[a] = std::min(size[a], length);
    size[b] = std::min(size[b], length);
    e = next;
  }
  std::uint64_t state = seed;
  const auto next_offset = [&state] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * (2.0 / 9007199254740992.0) - 1.0;  // [-1, 1), 53 bits
  };
  for (std::int32_t i = 0; i < nodes; ++i) {
    if (on_boundary[i]) continue;
    const double hx = size_x[i] < kNone ? size_x[i] : 0.0;
    const double hy = size_y[i] < kNone ? size_y[i] : 0.0;
    grid.x[i] += fraction * hx * next_offset();
    grid.y[i] += fraction * hy * next_offset();
  }
}

}  // namespace demfdm::fdm
