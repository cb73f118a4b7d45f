// The coupled run's column built in its interface's bore (build_column_in_interface), by radius expansion and
// by deposition: every ball inside the bore, no overlap above the run's limit once built, the count returned
// as the model holds it and as the porosity asks for, the interface left where it was defined and at rest,
// the same seed giving the same column.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "demfdm/dem/assembly_generation.hpp"
#include "demfdm/dem/coupling_interface.hpp"
#include "test_assemblies.hpp"

namespace demfdm::dem {
namespace {

constexpr double kWidth = 0.05, kDepth = 0.06;  // the bore; the plate lies across its top
constexpr double kRadiusMin = 0.002, kRadiusMax = 0.003;

ColumnBuilding column_spec(ColumnMethod method) {
  ColumnBuilding spec;
  spec.method = method;
  spec.layers.layers = 2;
  spec.layers.gradation.min_radius = kRadiusMin;
  spec.layers.gradation.max_radius = kRadiusMax;
  spec.layers.porosity = 0.2;
  spec.layers.tamp_stress = 20e3;
  spec.layers.tamp_cycles = 500;
  spec.layers.settle_ratio = 2e-2;
  spec.layers.max_settle_cycles = 3000;
  spec.target_porosity = 0.18;
  return spec;
}

ModelSettings settings_for(ColumnMethod method) {
  ModelSettings s;
  // Radius expansion needs no gravity (the default cell is weightless); deposition drops the grains.
  s.gravity_y = method == ColumnMethod::kDeposition ? -9.81 : 0.0;
  return s;
}

struct Built {
  Model model;
  BuiltColumn report;
  std::size_t interface_group = 0;
};

Built build(ColumnMethod method, std::uint64_t seed) {
  Built b{Model(settings_for(method), {testing::gravel(0.5)}, {testing::steel(0.3)}), {}};
  const InterfaceGeometry geometry = testing::lined_bore(kWidth, kDepth, kDepth);
  CouplingInterface iface(b.model, geometry);
  RandomStream random(seed);
  b.report = build_column_in_interface(b.model, iface, geometry, column_spec(method), random);
  b.interface_group = iface.wall_group();
  return b;
}

// Largest ball–ball overlap over the smaller radius, by brute force over all pairs (independent of the
// neighbour list the model reports from).
double largest_pair_overlap_ratio(const BallState& b) {
  double largest = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    for (std::size_t j = i + 1; j < b.size(); ++j) {
      const double overlap = b.radius[i] + b.radius[j] - std::hypot(b.x[i] - b.x[j], b.y[i] - b.y[j]);
      largest = std::max(largest, overlap / std::min(b.radius[i], b.radius[j]));
    }
  }
  return largest;
}

// `drawn_solid_area`: the area of the radii drawn; `all_kept`: no ball removed after drawing.
void expect_column_invariants(ColumnMethod method, double drawn_solid_area, bool all_kept) {
  const Built b = build(method, 5);
  const BallState& balls = b.model.balls();
  const double limit = ModelSettings{}.max_overlap_ratio;
  ASSERT_GT(balls.size(), 0u);
  EXPECT_EQ(b.report.ball_count, balls.size());
  EXPECT_EQ(b.model.settings().max_overlap_ratio, limit) << "the run's overlap limit is restored after building";
  EXPECT_LE(b.report.max_overlap_ratio, limit);
  EXPECT_LE(largest_pair_overlap_ratio(balls), limit);
  // Inside the bore: a ball may press into a wall by at most the overlap limit.
  for (std::size_t i = 0; i < balls.size(); ++i) {
    const double r = balls.radius[i], slack = limit * r;
    EXPECT_GE(balls.x[i] - r, -slack) << "ball " << i;
    EXPECT_LE(balls.x[i] + r, kWidth + slack) << "ball " << i;
    EXPECT_GE(balls.y[i] - r, -slack) << "ball " << i;
    EXPECT_LE(balls.y[i] + r, kDepth + slack) << "ball " << i;
  }
  // Each layer's radii are drawn until their area reaches its share of `drawn_solid_area`: at least that many
  // largest balls, fewer than that many smallest ones plus one a layer. Radii never grow past their drawn size,
  // so the area is below what was drawn plus one largest ball a layer.
  const int layers = column_spec(method).layers.layers;
  const double largest = std::numbers::pi * kRadiusMax * kRadiusMax;
  const double smallest = std::numbers::pi * kRadiusMin * kRadiusMin;
  if (all_kept) {
    EXPECT_GE(static_cast<double>(balls.size()), drawn_solid_area / largest);
    EXPECT_LT(static_cast<double>(balls.size()), drawn_solid_area / smallest + layers);
  }
  double area = 0.0, top = 0.0;
  for (std::size_t i = 0; i < balls.size(); ++i) {
    area += std::numbers::pi * balls.radius[i] * balls.radius[i];
    top = std::max(top, balls.y[i] + balls.radius[i]);
  }
  EXPECT_LT(area, drawn_solid_area + layers * largest);
  // Radius expansion fills each slice in place, up to the plate within one largest grain (a deposited column
  // settles below the plate after trimming: a seating gap the footing closes).
  if (method == ColumnMethod::kRadiusExpansion) {
    EXPECT_GT(top, kDepth - 2.0 * kRadiusMax);
  }
  // The interface is back where it was defined, at rest.
  const InterfaceGeometry geometry = testing::lined_bore(kWidth, kDepth, kDepth);
  const WallSystem& w = b.model.walls();
  const WallGroup& g = w.groups[b.interface_group];
  ASSERT_EQ(g.nodes.size(), geometry.node_x.size());
  for (std::size_t k = 0; k < g.nodes.size(); ++k) {
    EXPECT_EQ(w.nodes.x[g.nodes[k]], geometry.node_x[k]);
    EXPECT_EQ(w.nodes.y[g.nodes[k]], geometry.node_y[k]);
    EXPECT_EQ(w.nodes.vx[g.nodes[k]], 0.0);
    EXPECT_EQ(w.nodes.vy[g.nodes[k]], 0.0);
  }
}

TEST(ColumnInInterface, RadiusExpansionFillsTheBoreWithinTheLimits) {
  // Nothing is removed.
  const ColumnBuilding spec = column_spec(ColumnMethod::kRadiusExpansion);
  expect_column_invariants(ColumnMethod::kRadiusExpansion, (1.0 - spec.target_porosity) * kWidth * kDepth, true);
}

// Deposited over-full, (1 - porosity) (1 + overfill) of the bore drawn, and trimmed at the plate (balls removed).
TEST(ColumnInInterface, DepositionFillsTheBoreWithinTheLimits) {
  const ColumnBuilding spec = column_spec(ColumnMethod::kDeposition);
  const double drawn = (1.0 - spec.layers.porosity) * (1.0 + spec.overfill) * kWidth * kDepth;
  expect_column_invariants(ColumnMethod::kDeposition, drawn, false);
}

TEST(ColumnInInterface, SameSeedBuildsTheSameColumn) {
  const Built a = build(ColumnMethod::kRadiusExpansion, 11);
  const Built b = build(ColumnMethod::kRadiusExpansion, 11);
  ASSERT_EQ(a.model.balls().size(), b.model.balls().size());
  for (std::size_t i = 0; i < a.model.balls().size(); ++i) {
    EXPECT_EQ(a.model.balls().x[i], b.model.balls().x[i]);
    EXPECT_EQ(a.model.balls().y[i], b.model.balls().y[i]);
    EXPECT_EQ(a.model.balls().radius[i], b.model.balls().radius[i]);
  }
  const Built c = build(ColumnMethod::kRadiusExpansion, 12);
  EXPECT_NE(a.model.balls().x[0], c.model.balls().x[0]) << "another seed, another column";
}

}  // namespace
}  // namespace demfdm::dem
