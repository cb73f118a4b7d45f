#include "demfdm/dem/neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace demfdm::dem {

namespace {

struct CellGrid {
  double x0 = 0.0, y0 = 0.0, cell = 1.0;
  std::size_t nx = 1, ny = 1;
  std::size_t column(double x) const {
    const double c = std::floor((x - x0) / cell);
    return c <= 0.0 ? 0 : std::min(nx - 1, static_cast<std::size_t>(c));
  }
  std::size_t row(double y) const {
    const double c = std::floor((y - y0) / cell);
    return c <= 0.0 ? 0 : std::min(ny - 1, static_cast<std::size_t>(c));
  }
  // Cells are numbered along the shorter side first, so balls in neighbouring cells stay close in memory
  // (a wide box numbered row by row would put the next row of cells a whole box width away).
  bool column_major() const { return nx > ny; }
  std::size_t index(std::size_t cx, std::size_t cy) const { return column_major() ? cx * ny + cy : cy * nx + cx; }
};

CellGrid make_grid(const BallState& balls, double cell, std::size_t max_cells) {
  CellGrid grid;
  if (balls.size() == 0) return grid;
  double xmin = std::numeric_limits<double>::max(), ymin = xmin;
  double xmax = std::numeric_limits<double>::lowest(), ymax = xmax;
  for (std::size_t i = 0; i < balls.size(); ++i) {
    xmin = std::min(xmin, balls.x[i]);
    xmax = std::max(xmax, balls.x[i]);
    ymin = std::min(ymin, balls.y[i]);
    ymax = std::max(ymax, balls.y[i]);
  }
  grid.x0 = xmin;
  grid.y0 = ymin;
  grid.cell = cell;
  const double width = xmax - xmin, height = ymax - ymin;
  // Enlarge the cell until the grid fits the cell budget (far-flung balls must not allocate without bound).
  while ((std::floor(width / grid.cell) + 1.0) * (std::floor(height / grid.cell) + 1.0) >
         static_cast<double>(max_cells)) {
    grid.cell *= 2.0;
  }
  grid.nx = static_cast<std::size_t>(std::floor(width / grid.cell)) + 1;
  grid.ny = static_cast<std::size_t>(std::floor(height / grid.cell)) + 1;
  return grid;
}

double max_radius(const BallState& balls) {
  double r = 0.0;
  for (double v : balls.radius) r = std::max(r, v);
  return r;
}

// Counting sort of balls into cells: start[c]..start[c+1] index `sorted`.
void bin_balls(const BallState& balls, const CellGrid& grid, std::vector<std::uint32_t>& start,
               std::vector<std::uint32_t>& sorted) {
  const std::size_t cells = grid.nx * grid.ny;
  start.assign(cells + 1, 0);
  std::vector<std::uint32_t> cell_of(balls.size());
  for (std::size_t i = 0; i < balls.size(); ++i) {
    cell_of[i] = static_cast<std::uint32_t>(grid.index(grid.column(balls.x[i]), grid.row(balls.y[i])));
    ++start[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start[c + 1] += start[c];
  sorted.resize(balls.size());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < balls.size(); ++i) sorted[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
}

double point_segment_distance_squared(double px, double py, double ax, double ay, double bx, double by) {
  const double ex = bx - ax, ey = by - ay;
  const double len2 = ex * ex + ey * ey;
  double t = len2 > 0.0 ? ((px - ax) * ex + (py - ay) * ey) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double dx = px - (ax + t * ex), dy = py - (ay + t * ey);
  return dx * dx + dy * dy;
}

}  // namespace

std::vector<std::uint32_t> cell_order(const BallState& balls, double cell, std::size_t max_cells) {
  const CellGrid grid = make_grid(balls, cell, max_cells);
  std::vector<std::uint32_t> start, sorted;
  bin_balls(balls, grid, start, sorted);
  return sorted;
}

void build_neighbour_list(const BallState& balls, const WallSystem& walls, NeighbourList& list) {
  const double rmax = max_radius(balls);
  const double skin = list.skin;
  const CellGrid grid = make_grid(balls, 2.0 * rmax + skin, 4 * balls.size() + 16);
  std::vector<std::uint32_t> start, sorted;
  bin_balls(balls, grid, start, sorted);

  list.first.clear();
  list.second.clear();
  const auto consider = [&](std::uint32_t i, std::uint32_t j) {
    const double dx = balls.x[j] - balls.x[i], dy = balls.y[j] - balls.y[i];
    const double reach = balls.radius[i] + balls.radius[j] + skin;
    if (dx * dx + dy * dy < reach * reach) {
      list.first.push_back(std::min(i, j));
      list.second.push_back(std::max(i, j));
    }
  };
  // Half stencil: same cell (later balls), then east, north-west, north, north-east.
  constexpr int kStencil[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
  // Cells in index order (the order balls are sorted in), so pairs are generated with local memory access.
  const std::size_t major = grid.column_major() ? grid.nx : grid.ny;
  const std::size_t minor = grid.column_major() ? grid.ny : grid.nx;
  for (std::size_t outer = 0; outer < major; ++outer) {
    for (std::size_t inner = 0; inner < minor; ++inner) {
      const std::size_t cx = grid.column_major() ? outer : inner;
      const std::size_t cy = grid.column_major() ? inner : outer;
      const std::size_t c = grid.index(cx, cy);
      for (std::uint32_t a = start[c]; a < start[c + 1]; ++a) {
        const std::uint32_t i = sorted[a];
        for (std::uint32_t b = a + 1; b < start[c + 1]; ++b) consider(i, sorted[b]);
        for (const auto& offset : kStencil) {
          const long nxc = static_cast<long>(cx) + offset[0], nyc = static_cast<long>(cy) + offset[1];
          if (nxc < 0 || nyc < 0 || nxc >= static_cast<long>(grid.nx) || nyc >= static_cast<long>(grid.ny)) continue;
          const std::size_t d = grid.index(static_cast<std::size_t>(nxc), static_cast<std::size_t>(nyc));
          for (std::uint32_t b = start[d]; b < start[d + 1]; ++b) consider(i, sorted[b]);
        }
      }
    }
  }

  // Ball–segment candidates, then ordered by ball (and segment) for the closest-feature pass.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> candidates;
  const WallNodes& nodes = walls.nodes;
  for (std::size_t s = 0; s < walls.segment_count(); ++s) {
    if (balls.size() == 0) break;
    const double ax = nodes.x[walls.node_a[s]], ay = nodes.y[walls.node_a[s]];
    const double bx = nodes.x[walls.node_b[s]], by = nodes.y[walls.node_b[s]];
    const double pad = rmax + skin;
    const double lox = std::min(ax, bx) - pad, hix = std::max(ax, bx) + pad;
    const double loy = std::min(ay, by) - pad, hiy = std::max(ay, by) + pad;
    if (hix < grid.x0 || hiy < grid.y0) continue;
    if (lox > grid.x0 + grid.cell * static_cast<double>(grid.nx)) continue;
    if (loy > grid.y0 + grid.cell * static_cast<double>(grid.ny)) continue;
    const std::size_t c0 = grid.column(lox), c1 = grid.column(hix);
    const std::size_t r0 = grid.row(loy), r1 = grid.row(hiy);
    for (std::size_t cy = r0; cy <= r1; ++cy) {
      for (std::size_t cx = c0; cx <= c1; ++cx) {
        const std::size_t c = grid.index(cx, cy);
        for (std::uint32_t a = start[c]; a < start[c + 1]; ++a) {
          const std::uint32_t i = sorted[a];
          const double reach = balls.radius[i] + skin;
          if (point_segment_distance_squared(balls.x[i], balls.y[i], ax, ay, bx, by) < reach * reach) {
            candidates.emplace_back(i, static_cast<std::uint32_t>(s));
          }
        }
      }
    }
  }
  std::sort(candidates.begin(), candidates.end());
  list.wall_ball.resize(candidates.size());
  list.wall_segment.resize(candidates.size());
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    list.wall_ball[k] = candidates[k].first;
    list.wall_segment[k] = candidates[k].second;
  }

  list.x_at_build = balls.x;
  list.y_at_build = balls.y;
  list.node_x_at_build = nodes.x;
  list.node_y_at_build = nodes.y;
  ++list.build_count;
}

double max_ball_displacement_squared(const BallState& balls, const NeighbourList& list) {
  double worst = 0.0;
  for (std::size_t i = 0; i < balls.size(); ++i) {
    const double dx = balls.x[i] - list.x_at_build[i], dy = balls.y[i] - list.y_at_build[i];
    worst = std::max(worst, dx * dx + dy * dy);
  }
  return worst;
}

double max_node_displacement_squared(const WallNodes& nodes, const NeighbourList& list) {
  double worst = 0.0;
  if (list.node_x_at_build.size() != nodes.size()) return std::numeric_limits<double>::infinity();
  for (std::size_t v = 0; v < nodes.size(); ++v) {
    const double dx = nodes.x[v] - list.node_x_at_build[v], dy = nodes.y[v] - list.node_y_at_build[v];
    worst = std::max(worst, dx * dx + dy * dy);
  }
  return worst;
}

}  // namespace demfdm::dem
