#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "demfdm/dem/model.hpp"

namespace demfdm::dem {

// Boundary kinds of interface segments; the codes equal protocol::BoundaryKind's.
enum class InterfaceBoundary : std::uint8_t {
  kOther = 0,
  kColumnSide = 1,
  kColumnBase = 2,
  kLoadingPlate = 3,
  kSymmetryAxis = 4,
  kRigidBase = 5,
};

// The FDM–DEM interface as the FDM side defines it: nodes (ids and positions) and segments (pairs of node
// indices into these arrays, each with a boundary kind). Layout as protocol::InterfaceDefinition.
struct InterfaceGeometry {
  std::vector<std::uint32_t> node_id;
  std::vector<double> node_x, node_y;
  std::vector<std::uint32_t> segment_a, segment_b;
  std::vector<InterfaceBoundary> segment_boundary;
};

// What the FDM side gets back each cycle besides the segment loads (as protocol::DemSummary).
struct CouplingSummary {
  double plate_reaction_x = 0.0, plate_reaction_y = 0.0;  // force of the balls on the loading-plate segments
  double max_overlap_ratio = 0.0;
  double unbalanced_force_ratio = 0.0;                    // only when asked for (costs one force pass)
  double kinetic_energy = 0.0;
  std::uint32_t particle_count = 0, contact_count = 0;
};

// The DEM side of the coupled run: the interface becomes one wall group with externally driven nodes.
// Per cycle the caller sets node velocities (FDM grid-node velocities), steps with the FDM's dt and reads
// per-segment force and moment about the segment midpoint (the force the balls exert on the segment), the
// per-node contact stiffness and a summary. Node and segment arrays are always in definition order.
class CouplingInterface {
 public:
  // Validates the geometry (counts, index ranges, finite coordinates, no zero-length segment, at most
  // 262144 nodes and segments) and adds it to `model` as wall group `name`. Throws std::invalid_argument.
  CouplingInterface(Model& model, const InterfaceGeometry& geometry, std::uint8_t wall_material = 0,
                    const std::string& name = "interface");

  // Re-attaches to an interface group already in `model` (after Model::load from a checkpoint): the group index
  // and the segment kinds saved by the caller. Throws std::invalid_argument if they do not fit the group.
  CouplingInterface(Model& model, std::size_t existing_group, std::vector<InterfaceBoundary> segment_boundary);

  // Gives the segments of one boundary kind another wall material (an index into the model's wall materials):
  // the coupled cell's symmetry axis, plate and base are smooth, its clay interface rough.
  void set_boundary_material(InterfaceBoundary kind, std::uint8_t material);

  std::size_t node_count() const { return node_count_; }
  std::size_t segment_count() const { return boundary_.size(); }
  std::size_t wall_group() const { return group_; }
  const std::vector<InterfaceBoundary>& segment_boundary() const { return boundary_; }

  // Velocities over the coming step (m/s), one per node. Throws std::invalid_argument on a count mismatch or a
  // non-finite value.
  void set_node_velocities(std::span<const double> vx, std::span<const double> vy);
  // Moves the nodes to the given positions (sent periodically against drift between the two sides).
  void reset_node_positions(std::span<const double> x, std::span<const double> y);

  // The loads of the walls where they stand (the interface as built, before the first step: SPEC.md 5.5's
  // initial loads). Nothing moves; a no-op if the present loads are already measured.
  void measure_loads() { model_.measure_forces(); }
  // One DEM cycle with step dt (refused above the critical step unless the model's force_timestep is set):
  // the particles move under the loads last measured, the walls by their velocities, then the loads are
  // measured at the new positions (Model::cycle_forces_last), so they belong to the end of the step.
  void step(double dt);
  double critical_timestep() { return model_.critical_timestep(); }

  // The loads last measured (by the last step or measure_loads).
  void segment_loads(std::vector<double>& fx, std::vector<double>& fy, std::vector<double>& moment) const;
  // Per node: the Gershgorin row sum of the contact stiffness (wall_contact_kernel.cpp), each contact's share
  // split between its segment's nodes as its force is.
  void node_stiffness(std::vector<double>& stiffness) const;
  CouplingSummary summary(bool with_unbalanced_force_ratio);

  // Bounding box of the nodes of every segment except loading plates.
  void bounding_box(double& x_min, double& x_max, double& y_min, double& y_max) const;

 private:
  Model& model_;
  std::size_t group_ = 0;
  std::size_t node_count_ = 0;
  std::vector<InterfaceBoundary> boundary_;
};

}  // namespace demfdm::dem
