#pragma once
#include <cstdint>

#include "demfdm/fdm/grid.hpp"

namespace demfdm::fdm {

// Moves every interior node of `grid` (a node on no boundary edge; a boundary edge belongs to one zone only)
// by up to `fraction` of its local zone size in x and in y, so a structured grid becomes one of general
// quadrilaterals (the patch test's distorted grid, a mesh-quality study). Boundary nodes, and so every
// boundary and interface line, stay where they are. Local size in x: the shortest |dx| of the node's edges
// that run mostly along x (|dx| >= |dy|); in y likewise. Offsets are fraction * size * r with r in [-1, 1)
// from a 64-bit linear congruential generator (Knuth's MMIX constants) seeded with `seed`, drawn x then y
// for each interior node in id order: the same seed gives the same grid on every machine.
// Throws std::invalid_argument unless 0 <= fraction < 1. Does not validate the result: on a uniform grid a
// sub-triangle can fold from fraction 0.25 on (two nodes of one edge each moved 2 fraction h toward each
// other across the diagonal), so call validate_grid after it.
void distort_interior_nodes(Grid& grid, double fraction, std::uint64_t seed);

}  // namespace demfdm::fdm
