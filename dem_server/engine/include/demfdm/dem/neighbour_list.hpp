#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "demfdm/dem/ball_state.hpp"
#include "demfdm/dem/wall_state.hpp"

namespace demfdm::dem {

// Verlet neighbour list over a cell grid. Pairs closer than r_i + r_j + skin are listed; the list stays valid
// until some ball has moved more than skin/2 (two balls approaching each other then close at most `skin`), or a
// ball plus a wall node together moved more than skin.
struct NeighbourList {
  double skin = 0.0;
  std::vector<std::uint32_t> first, second;          // ball pairs, first < second after the spatial sort
  std::vector<std::uint32_t> wall_ball, wall_segment;  // ball–segment candidates, ordered by ball
  std::vector<double> x_at_build, y_at_build;         // ball positions when built
  std::vector<double> node_x_at_build, node_y_at_build;
  std::size_t build_count = 0;
};

// Counting sort of balls by cell of a grid with cell size `cell`, row-major; returns the order (new -> old).
// The grid is clipped to at most `max_cells` cells by enlarging the cell, so far-flung balls cannot make it
// allocate without bound.
std::vector<std::uint32_t> cell_order(const BallState& balls, double cell, std::size_t max_cells);

// Fills list.first/second and list.wall_ball/wall_segment for the current positions (balls in any order).
void build_neighbour_list(const BallState& balls, const WallSystem& walls, NeighbourList& list);

// Largest squared ball displacement since the last build, and the same for wall nodes.
double max_ball_displacement_squared(const BallState& balls, const NeighbourList& list);
double max_node_displacement_squared(const WallNodes& nodes, const NeighbourList& list);

}  // namespace demfdm::dem
