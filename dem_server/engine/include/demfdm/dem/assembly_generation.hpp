#pragma once
#include <cstdint>
#include <vector>

#include "demfdm/dem/coupling_interface.hpp"
#include "demfdm/dem/gradation.hpp"
#include "demfdm/dem/model.hpp"
#include "demfdm/dem/random_stream.hpp"

namespace demfdm::dem {

// Radius expansion (PFC's method) inside a simple polygon: radii are drawn until their area makes the target
// porosity, balls are placed without overlap at a fraction of their size, then all radii are grown in small steps
// with contact friction off, cycling after each step, and the assembly is cycled to equilibrium. Growth stops
// early when the assembly jams (overlaps no longer relax below overlap_before_growth), so the porosity reached
// may be above the target: measure it. The walls that hold the balls must already be in the model.
struct RadiusExpansion {
  std::vector<double> polygon_x, polygon_y;  // counter-clockwise or clockwise, no self-intersection
  Gradation gradation;
  double porosity = 0.16;           // target 2D porosity (area of voids / area of the polygon)
  std::uint8_t material = 0;
  double initial_scale = 0.6;       // radii at placement, relative to the final ones
  double growth_per_step = 1.01;    // radius factor per expansion step
  std::uint64_t cycles_per_step = 40;
  double overlap_before_growth = 0.02;  // largest overlap / radius at which the next growth step may start
  double equilibrium_ratio = 1e-3;  // unbalanced force ratio that ends the final cycling
  std::uint64_t max_equilibrium_cycles = 20000;
  std::uint64_t max_balls = 2000000;
};

// Returns the ids of the new balls.
std::vector<std::uint32_t> generate_by_radius_expansion(Model& model, const RadiusExpansion& spec,
                                                        RandomStream& random);

// Layer-by-layer deposition under gravity with compaction, the way a stone column is built: each layer's balls
// are placed loosely above the current surface, settle under gravity, and are tamped by a temporary servo plate
// pressing at `tamp_stress`, which is then removed. Needs gravity along -y in the model settings.
struct LayeredDeposition {
  double x_min = 0.0, x_max = 0.0;  // bore between the walls
  double y_bottom = 0.0;            // bore floor
  double height = 0.0;              // target height of the compacted column
  int layers = 5;
  Gradation gradation;
  double porosity = 0.18;           // expected compacted porosity (sets how many balls a layer gets)
  std::uint8_t material = 0;
  std::uint8_t plate_material = 0;
  double tamp_stress = 50e3;        // Pa
  double settle_ratio = 5e-3;
  std::uint64_t max_settle_cycles = 20000;
  std::uint64_t tamp_cycles = 3000;
  std::uint64_t max_balls = 2000000;
};

std::vector<std::uint32_t> generate_by_layered_deposition(Model& model, const LayeredDeposition& spec,
                                                          RandomStream& random);

// Builds a column by layered deposition in the rectangular bore given by the interface's bounding box
// (x range of the nodes, floor at their lowest y); `spec.x_min`, `x_max` and `y_bottom` are overwritten,
// `spec.height` is the column height. The interface nodes are held still meanwhile.
std::vector<std::uint32_t> generate_column_in_interface(Model& model, CouplingInterface& interface,
                                                        LayeredDeposition spec, RandomStream& random);

// How the coupled run's column is built in the bore its interface encloses ([dem.column] of a coupled scene).
enum class ColumnMethod : std::uint8_t {
  // Layer by layer, each layer's balls placed small in its slice of the bore and grown to target_porosity, then
  // cycled: dense and flush with the plate even in a bore a few grains wide.
  kRadiusExpansion,
  // Each layer dropped and tamped (generate_by_layered_deposition): closer to construction but loose and
  // arching in a narrow bore.
  kDeposition,
};

struct ColumnBuilding {
  ColumnMethod method = ColumnMethod::kRadiusExpansion;
  // layers, gradation, porosity, material, tamping, settling and max_balls; the bore (x range, floor, height)
  // is taken from the interface.
  LayeredDeposition layers;
  double overfill = 0.1;           // deposition: column deposited this fraction taller than its bore, then trimmed
  double target_porosity = 0.16;   // radius expansion: porosity each layer is grown to
  // Radius expansion: after growing, radii shrink by this fraction to release the stress the growth locked in
  // against the walls (a column at rest is loaded by its own weight only); the column then settles.
  double release_shrink = 0.002;
  // The fewest mean grain diameters the bore's full width must hold (issue 12: a column of grains, not of five);
  // checked against the gradation when the scene is read.
  std::int64_t min_grains_across = 20;
};

// What was built: the model's ball count and largest overlap ratio after the last settling cycle.
struct BuiltColumn {
  std::size_t ball_count = 0;
  double max_overlap_ratio = 0.0;
};

// Builds the column in the bore of `interface` (added to `model` from `geometry`, nodes still at the
// geometry's positions) and leaves the interface nodes there, at rest. Radius expansion fills the bore's
// bounding box in spec.layers horizontal slices; the run's overlap limit (settings().max_overlap_ratio) is
// raised to 0.5 while radii grow against the walls and restored once the column has settled. Deposition
// lifts the loading plate out of the way, deposits an over-full column, trims it at the plate's level (keeping
// balls reaching above it by at most 2 % of the smallest radius) and lets it settle under the plate.
BuiltColumn build_column_in_interface(Model& model, CouplingInterface& interface, const InterfaceGeometry& geometry,
                                      const ColumnBuilding& spec, RandomStream& random);

}  // namespace demfdm::dem
