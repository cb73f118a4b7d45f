#pragma once
// Small assemblies shared by the multi-ball tests.
#include <cmath>
#include <cstdint>

#include "demfdm/dem/assembly_generation.hpp"
#include "demfdm/dem/coupling_interface.hpp"
#include "demfdm/dem/model.hpp"
#include "demfdm/dem/random_stream.hpp"

namespace demfdm::dem::testing {

using demfdm::dem::RandomStream;

// Square box of side `side` as one closed chain of four segments (group "box"), lower-left corner at the origin.
inline void add_box(Model& m, double side, double height = -1.0) {
  if (height < 0.0) height = side;
  m.add_wall("box", {0.0, side, side, 0.0}, {0.0, 0.0, height, height}, {{0u, 1u}, {1u, 2u}, {2u, 3u}, {3u, 0u}});
}

// n x n lattice of balls (radii uniform in [0.6, 0.9] of half the spacing) with random velocities up to `speed`.
inline void add_gas(Model& m, int n, double side, double speed, std::uint64_t seed) {
  RandomStream random(seed);
  const double spacing = side / n;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double r = 0.5 * spacing * random.uniform(0.6, 0.9);
      const std::uint32_t id = m.add_ball((i + 0.5) * spacing, (j + 0.5) * spacing, r);
      const std::size_t k = m.index_of(id);
      m.balls().vx[k] = random.uniform(-speed, speed);
      m.balls().vy[k] = random.uniform(-speed, speed);
      m.balls().omega[k] = random.uniform(-speed, speed) / r;
    }
  }
}

// Triangular lattice of equal balls (radius r) pressed together by `squeeze` (overlap = squeeze x 2r per contact)
// inside a box whose walls press the outer balls by the same overlap: every contact persists under small motion.
inline void add_pressed_lattice(Model& m, int columns, int rows, double r, double squeeze) {
  const double a = 2.0 * r * (1.0 - squeeze);
  const double h = a * std::sqrt(3.0) / 2.0;
  const double inset = r * (1.0 - 2.0 * squeeze);
  for (int j = 0; j < rows; ++j) {
    const int n = (j % 2 == 0) ? columns : columns - 1;
    for (int i = 0; i < n; ++i) m.add_ball(inset + a * (i + 0.5 * (j % 2)), inset + h * j, r);
  }
  const double width = 2.0 * inset + a * (columns - 1), height = 2.0 * inset + h * (rows - 1);
  m.add_wall("box", {0.0, width, width, 0.0}, {0.0, 0.0, height, height}, {{0u, 1u}, {1u, 2u}, {2u, 3u}, {3u, 0u}});
}

// Dense packing of about `count` balls (radii 4..6 mm) in a box by radius expansion.
// Generated without gravity (restored afterwards), so the balls fill the square.
inline void add_packing(Model& m, double side, std::uint64_t seed, double porosity = 0.22) {
  const double gravity = m.settings().gravity_y;
  m.settings().gravity_y = 0.0;
  RadiusExpansion spec;
  spec.polygon_x = {0.0, side, side, 0.0};
  spec.polygon_y = {0.0, 0.0, side, side};
  spec.gradation.min_radius = 0.004;
  spec.gradation.max_radius = 0.006;
  spec.porosity = porosity;
  spec.max_equilibrium_cycles = 3000;
  RandomStream random(seed);
  generate_by_radius_expansion(m, spec, random);
  m.settings().gravity_y = gravity;
}

inline BallMaterial gravel(double friction = 0.5) {
  BallMaterial b;
  b.density = 2650.0;
  b.kn = 2e7;
  b.ks = 1e7;
  b.friction = friction;
  return b;
}

inline WallMaterial steel(double friction = 0.0) {
  WallMaterial w;
  w.kn = 1e7;
  w.ks = 5e6;
  w.friction = friction;
  return w;
}

// A bore of the given width and depth lined by an interface as the FDM side defines one: left side, base and
// right side as a chain of segments (six per side, two across the base), and a loading plate across the top at
// `plate_y` (its own two nodes, overhanging the bore by 0.01 on each side).
inline InterfaceGeometry lined_bore(double width, double depth, double plate_y) {
  InterfaceGeometry g;
  const auto node = [&](double x, double y) {
    g.node_id.push_back(static_cast<std::uint32_t>(100 + g.node_x.size()));
    g.node_x.push_back(x);
    g.node_y.push_back(y);
    return static_cast<std::uint32_t>(g.node_x.size() - 1);
  };
  const auto segment = [&](std::uint32_t a, std::uint32_t b, InterfaceBoundary kind) {
    g.segment_a.push_back(a);
    g.segment_b.push_back(b);
    g.segment_boundary.push_back(kind);
  };
  constexpr int kSideSegments = 6;
  std::uint32_t previous = node(0.0, depth);
  for (int k = kSideSegments - 1; k >= 0; --k) {
    const std::uint32_t n = node(0.0, depth * k / kSideSegments);
    segment(previous, n, InterfaceBoundary::kColumnSide);
    previous = n;
  }
  const std::uint32_t mid = node(0.5 * width, 0.0);
  segment(previous, mid, InterfaceBoundary::kColumnBase);
  const std::uint32_t corner = node(width, 0.0);
  segment(mid, corner, InterfaceBoundary::kColumnBase);
  previous = corner;
  for (int k = 1; k <= kSideSegments; ++k) {
    const std::uint32_t n = node(width, depth * k / kSideSegments);
    segment(previous, n, InterfaceBoundary::kColumnSide);
    previous = n;
  }
  const std::uint32_t p0 = node(-0.01, plate_y), p1 = node(width + 0.01, plate_y);
  segment(p0, p1, InterfaceBoundary::kLoadingPlate);
  return g;
}

}  // namespace demfdm::dem::testing
