#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "demfdm/fdm/grid.hpp"

namespace demfdm::fdm {

// Coordinates of the zone boundaries of `zones` zones between start and end whose sizes grow geometrically:
// size_{k+1} = ratio * size_k (ratio 1: uniform; ratio < 1: zones shrink toward `end`). Throws
// std::invalid_argument unless zones >= 1, ratio > 0, start != end and all finite.
std::vector<double> graded_lines(double start, double end, std::int32_t zones, double ratio);

// Concatenates two sets of lines that share an end point (first.back() == second.front()).
std::vector<double> join_lines(const std::vector<double>& first, const std::vector<double>& second);

// Tensor-product grid over the strictly increasing lines: node (i, j) at (x_lines[i], y_lines[j]) has id
// j * nx1 + i (nx1 = x_lines.size()); zone (i, j) has id j * nx + i.
Grid make_rectangular_grid(const std::vector<double>& x_lines, const std::vector<double>& y_lines);

// Same lattice, keeping only the zones (i, j) for which keep_zone(i, j) is true; nodes no kept zone uses are
// dropped and the rest renumbered in lattice order (j major), zones likewise.
Grid make_structured_grid(const std::vector<double>& x_lines, const std::vector<double>& y_lines,
                          const std::function<bool(std::int32_t i, std::int32_t j)>& keep_zone);

// Quarter annulus (0 <= theta <= pi/2) between the radii in `radii` (strictly increasing, radii[0] > 0) with
// `tangential_zones` equal angular zones; node (i, j) at radius radii[i], angle j * (pi/2) / tangential_zones,
// id j * radii.size() + i. Used for the Lame cylinder and the Salencon hole.
Grid make_quarter_annulus(const std::vector<double>& radii, std::int32_t tangential_zones);

}  // namespace demfdm::fdm
