#pragma once
#include <utility>
#include <vector>

#include "demfdm/dem/random_stream.hpp"

namespace demfdm::dem {

// Grain size distribution. Either uniform in radius between min_radius and max_radius (sieve empty), or a
// piecewise-linear sieve curve of (diameter, percent passing by mass) points with increasing diameters, percent
// non-decreasing from 0 to 100. For disks mass ~ d^2, so a bin holding mass fraction w between diameters a and b
// (diameter uniform inside) holds a number fraction ~ w / E[d^2], E[d^2] = (a^2 + a b + b^2) / 3.
struct Gradation {
  double min_radius = 0.0, max_radius = 0.0;
  std::vector<std::pair<double, double>> sieve;
};

// Throws std::invalid_argument naming what is wrong.
void validate(const Gradation& gradation);
double sample_radius(const Gradation& gradation, RandomStream& random);
double smallest_radius(const Gradation& gradation);
double largest_radius(const Gradation& gradation);

}  // namespace demfdm::dem
