#include "demfdm/fdm_coupled/loading_schedule.hpp"

#include <algorithm>

#include "demfdm/fdm_coupled/state_stream.hpp"

namespace demfdm::fdm_coupled {

bool LoadingSchedule::start_over(std::uint64_t cycle) {
  if (start_cycles_ >= 0) return true;
  const auto& s = settings_;
  const auto c = static_cast<std::int64_t>(cycle);
  const bool released = c > 1 + s.release_cycles;
  const bool at_rest_enough = s.start_ratio_limit > 0.0 ? released && in_equilibrium_ : c > s.settle_cycles;
  if (!at_rest_enough && c <= s.settle_cycles) return false;
  start_cycles_ = c - 1;
  start_converged_ = s.start_ratio_limit > 0.0 && at_rest_enough;
  return true;
}

void LoadingSchedule::note_equilibrium(std::uint64_t cycle, double fdm_ratio, double dem_ratio, bool seated) {
  const double limit = settings_.start_ratio_limit;
  // A ratio of exactly 0 is one not measured (a DEM side without particles in contact reports 0 too, but then
  // nothing holds the column and the start should not be called converged on it).
  in_equilibrium_ = limit > 0.0 && seated && static_cast<std::int64_t>(cycle) > 1 + settings_.release_cycles &&
                    fdm_ratio > 0.0 && fdm_ratio < limit && dem_ratio > 0.0 && dem_ratio < limit;
}

std::optional<double> LoadingSchedule::velocity(std::uint64_t cycle, double dt) {
  const auto& s = settings_;
  const bool reached = target_reached();
  if (reached && held_cycles_++ >= s.hold_cycles) return std::nullopt;
  const bool load_now = !reached && start_over(cycle);
  double v = load_now ? s.footing_velocity : 0.0;
  if (load_now && s.ramp_settlement > 0.0) {
    const double t_ramp = 2.0 * s.ramp_settlement / s.footing_velocity;
    const double t_loading = static_cast<double>(static_cast<std::int64_t>(cycle) - start_cycles_) * dt;
    v *= std::min(1.0, t_loading / t_ramp);
  }
  if (v * dt > s.target_settlement - settlement_) v = (s.target_settlement - settlement_) / dt;
  footing_velocity_ = v;
  loading_ = load_now;
  return v;
}

void LoadingSchedule::save(std::ostream& o) const {
  put(o, footing_velocity_);
  put(o, settlement_);
  put<std::uint8_t>(o, loading_ ? 1 : 0);
  put(o, held_cycles_);
  put(o, start_cycles_);
  put<std::uint8_t>(o, start_converged_ ? 1 : 0);
  put<std::uint8_t>(o, in_equilibrium_ ? 1 : 0);
}

void LoadingSchedule::load(std::istream& i) {
  footing_velocity_ = get<double>(i);
  settlement_ = get<double>(i);
  loading_ = get<std::uint8_t>(i) != 0;
  held_cycles_ = get<std::int64_t>(i);
  start_cycles_ = get<std::int64_t>(i);
  start_converged_ = get<std::uint8_t>(i) != 0;
  in_equilibrium_ = get<std::uint8_t>(i) != 0;
}

}  // namespace demfdm::fdm_coupled
