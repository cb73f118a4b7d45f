#pragma once
#include <cstdint>
#include <istream>
#include <optional>
#include <ostream>

#include "demfdm/fdm_config/unit_cell_scene.hpp"

namespace demfdm::fdm_coupled {

// The footing's programme from [loading]: at rest for the start, then down at footing_velocity v to
// target_settlement, landing on it exactly in the last loading cycle, then at rest for hold_cycles.
// With ramp_settlement s_r > 0 the speed rises linearly in time from 0 over t_r = 2 s_r / v, so the
// settlement is s(t) = v t^2 / (2 t_r) until s_r and v (t - t_r / 2) after (t from the first loading cycle).
// Why a ramp: a footing started at full speed sends a compression wave into the clay with the impact stress
// rho v c (c the clay's P-wave speed), tens of kPa at 0.3 m/s, against a static footing stress of that order in
// the first millimetres; the ramp keeps the start quasi-static too.
// The start lasts settle_cycles, or with start_ratio_limit > 0 until both sides are in equilibrium after the
// bore's release (note_equilibrium), at most settle_cycles.
class LoadingSchedule {
 public:
  explicit LoadingSchedule(const fdm_config::LoadingSettings& settings) : settings_(settings) {}

  // The footing velocity (m/s, positive downward) for `cycle` (counted from the run's start) stepped by dt;
  // nullopt once the target is reached and held for hold_cycles.
  std::optional<double> velocity(std::uint64_t cycle, double dt);
  // The mean unbalanced force ratios of the two sides measured after `cycle` (a history row's) and whether the
  // plate is seated (seating_plate.hpp): the start ends in the next cycle when both ratios are below
  // start_ratio_limit, the plate is seated and the bore's release is over.
  void note_equilibrium(std::uint64_t cycle, double fdm_ratio, double dem_ratio, bool seated);
  // The start's last cycle once loading began (-1 before), and whether it ended in equilibrium.
  std::int64_t start_cycles() const { return start_cycles_; }
  bool start_converged() const { return start_converged_; }
  // The footing moved by velocity * dt (the cycle's step done).
  void advance(double velocity, double dt) { settlement_ += velocity * dt; }

  double settlement() const { return settlement_; }
  double target() const { return settings_.target_settlement; }
  double footing_velocity() const { return footing_velocity_; }  // the last velocity() returned
  bool loading() const { return loading_; }  // the last cycle moved the footing by the programme
  // The target reached and held: the run's last cycle.
  bool held_to_the_end() const { return target_reached() && held_cycles_ >= settings_.hold_cycles; }

  // Checkpoint state: velocity, settlement, loading flag, hold cycles counted, the start's state.
  void save(std::ostream& out) const;
  void load(std::istream& in);

 private:
  bool target_reached() const { return settlement_ >= settings_.target_settlement - 1e-15; }
  bool start_over(std::uint64_t cycle);

  fdm_config::LoadingSettings settings_;
  double settlement_ = 0.0;        // m
  double footing_velocity_ = 0.0;  // m/s, positive downward
  bool loading_ = false;
  std::int64_t held_cycles_ = 0;
  std::int64_t start_cycles_ = -1;  // the start's last cycle (-1: not over yet)
  bool start_converged_ = false;
  bool in_equilibrium_ = false;    // the last note's verdict
};

}  // namespace demfdm::fdm_coupled
