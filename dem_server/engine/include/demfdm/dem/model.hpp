#pragma once
#include <cstdint>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "demfdm/dem/ball_state.hpp"
#include "demfdm/dem/contact_history.hpp"
#include "demfdm/dem/contact_parameters.hpp"
#include "demfdm/dem/contact_report.hpp"
#include "demfdm/dem/energy_budget.hpp"
#include "demfdm/dem/model_settings.hpp"
#include "demfdm/dem/motion_frequency.hpp"
#include "demfdm/dem/motion_integrator.hpp"
#include "demfdm/dem/neighbour_list.hpp"
#include "demfdm/dem/wall_contact_kernel.hpp"
#include "demfdm/dem/wall_state.hpp"

namespace demfdm::dem {

// What the last cycle measured, cheap to read every cycle.
struct CycleReport {
  double timestep = 0.0;
  double max_overlap_ratio = 0.0;
  std::uint32_t ball_contacts = 0, wall_contacts = 0;
};

// A 2D disk assembly with walls: owns the state arrays and runs the cycle
//   rebuild neighbours if needed -> wall velocities -> contact forces -> law of motion -> move wall nodes -> checks.
// The physics lives in the kernels (ball_contact_kernel, wall_contact_kernel, motion_integrator); this class only
// sequences them and keeps the bookkeeping (history across rebuilds, energy, instability checks).
class Model {
 public:
  Model(ModelSettings settings, std::vector<BallMaterial> ball_materials, std::vector<WallMaterial> wall_materials);

  // Set-up. Adding or removing entities invalidates the neighbour list (rebuilt at the next cycle).
  std::uint32_t add_ball(double x, double y, double radius, std::uint8_t material = 0);
  std::size_t add_wall(const std::string& name, const std::vector<double>& node_x, const std::vector<double>& node_y,
                       const std::vector<std::pair<std::uint32_t, std::uint32_t>>& segments,
                       std::uint8_t material = 0);
  void remove_wall(std::size_t group);
  // Multiplies every radius by `factor`, updating masses and inertias (radius expansion).
  void scale_radii(double factor);
  // Sets the density scaling f (model_settings.hpp) of every ball present and to come, e.g. a sample generated and
  // consolidated with its true inertia, then loaded slowly with f. Velocities are kept (so the momentum changes
  // by f: call it at rest); the critical step is re-estimated.
  void set_density_scaling(double f);
  // Keeps the balls whose keep[index] is non-zero; contact histories of the survivors are kept.
  void remove_balls(const std::vector<char>& keep);

  // One cycle with the automatic or fixed step, or with the given step (the coupled run's). Returns the step used.
  double cycle();
  double cycle(double dt);
  // The coupled cycle (SPEC.md 5.6): the same phases with the contact forces last. The balls move under the
  // forces measured at the end of the previous cycle (or by measure_forces), every wall node moves by its
  // velocity (the interface's: the peer's v at t + dt/2), then the contact forces are computed with balls and
  // walls at t + dt. So the wall loads a caller reads after it belong to t + dt, the start of the peer's next
  // cycle: with the peer's leapfrog this is the central-difference scheme of the coupled system, the order of
  // Itasca's wall-zone coupling. Once used, the model stays in this order (cycle() refuses: the forces measured
  // last would act twice).
  double cycle_forces_last(double dt);
  // The contact forces at the present positions, without moving anything (the loads of the walls as built).
  void measure_forces();
  bool forces_pending() const { return forces_pending_; }
  void run(std::uint64_t cycles);

  // Cycles until the unbalanced force ratio falls below `ratio` (tested every `interval` cycles) or `max_cycles`
  // pass; returns the cycles run.
  std::uint64_t settle(double ratio, std::uint64_t max_cycles, std::uint64_t interval = 100);

  BallState& balls() { return balls_; }
  const BallState& balls() const { return balls_; }
  WallSystem& walls() { return walls_; }
  const WallSystem& walls() const { return walls_; }
  ModelSettings& settings() { return settings_; }
  const ModelSettings& settings() const { return settings_; }
  std::vector<BallMaterial>& ball_materials() { return ball_materials_; }
  std::vector<WallMaterial>& wall_materials() { return wall_materials_; }
  // Call after editing materials in place.
  void refresh_materials();

  std::uint64_t cycle_count() const { return cycle_; }
  double time() const { return time_; }
  const CycleReport& last_cycle() const { return report_; }
  // Critical step estimate for the current contacts (rebuilds the neighbour list first if needed).
  double critical_timestep();
  // Index of the ball with permanent id `id`, or npos.
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);
  std::size_t index_of(std::uint32_t id) const;

  // Measurements (computed on demand).
  EnergyState energy_state() const;
  // Kinetic energy alone (one pass over the balls; energy_state() also sums the strain over all contacts).
  double kinetic_energy() const;
  const EnergyBudget& energy_budget() const { return budget_; }
  ContactReport contacts() const;
  // Mean |net force| over balls (contact + body forces) / mean |contact force| over contacts (PFC's ratio).
  double unbalanced_force_ratio();

  // Marks the neighbour list stale and restarts the energy-growth reference and the motion-frequency window
  // (after editing state by hand).
  void invalidate_neighbours() {
    needs_rebuild_ = true;
    reset_stability_references();
  }
  const NeighbourList& neighbours() const { return list_; }
  const WallContactList& wall_contacts() const { return wall_contacts_; }

  // Checkpoint of the complete state; a loaded model continues bitwise identically.
  void save(std::ostream& out) const;
  static Model load(std::istream& in);

 private:
  void rebuild();
  void update_wall_velocities(double dt);
  // The phases of a cycle.
  struct ForcePhase {
    ContactPassResult balls, walls;
  };
  double choose_timestep(double requested_dt) const;
  ForcePhase contact_forces(double dt);   // contact passes + wall group measures
  MotionResult motion(double dt);         // law of motion, wall nodes moved, cycle count and time advanced
  void account_forces(const ForcePhase& f);
  void check_motion(const MotionResult& motion) const;
  void check_overlaps(const ForcePhase& f) const;
  void check_stability_if_due();
  void sample_motion_frequency_if_due(double dt);
  void check_motion_frequency();
  double reevaluated_net_force_sum();
  double pending_net_force_sum() const;
  void measure_wall_groups();
  void check_energy_growth();
  void reset_stability_references() {
    energy_reference_valid_ = false;
    motion_frequency_.clear();
  }

  ModelSettings settings_;
  std::vector<BallMaterial> ball_materials_;
  std::vector<WallMaterial> wall_materials_;
  PairParameterTable pair_table_;
  std::vector<PairParameters> wall_parameters_;

  BallState balls_;
  WallSystem walls_;
  NeighbourList list_;
  BallPairHistory history_;
  WallContactList wall_contacts_, wall_contacts_scratch_;  // this cycle's and the list the next one fills
  WallContactScratch wall_scratch_;                         // the wall kernel's working space
  HistoryByIds pending_history_;  // histories saved by remove_balls, restored at the next rebuild
  bool history_pending_ = false;
  std::vector<std::uint32_t> index_of_id_;
  std::uint32_t next_id_ = 0;

  bool needs_rebuild_ = true;
  bool forces_pending_ = false;  // ball and wall forces of the present positions measured, not yet acted
  std::uint64_t cycle_ = 0;
  double time_ = 0.0;
  double timestep_ = 0.0;
  double critical_timestep_ = 0.0;
  CycleReport report_;
  EnergyBudget budget_;
  bool walls_moved_since_check_ = false;
  bool energy_reference_valid_ = false;
  double energy_reference_ = 0.0;       // kinetic + strain at the last check
  double energy_work_reference_ = 0.0;  // external work done up to the last check
  MotionFrequencyWindow motion_frequency_;  // the balls' velocities over the cycles before the next check
};

}  // namespace demfdm::dem
