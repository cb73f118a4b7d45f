#include "demfdm/fdm_coupled/loading_schedule.hpp"

#include <algorithm>

#include "demfdm/fdm_coupled/state_stream.hpp"

namespace demfdm::fdm_coupled {

std::optional<double> LoadingSchedule::velocity(std::uint64_t cycle, double dt) {
  const auto& s = settings_;
  const bool reached = target_reached();
  if (reached && held_cycles_++ >= s.hold_cycles) return std::nullopt;
  const bool load_now = !reached && static_cast<std::int64_t>(cycle) > s.settle_cycles;
  double v = load_now ? s.footing_velocity : 0.0;
  if (load_now && s.ramp_settlement > 0.0) {
    const double t_ramp = 2.0 * s.ramp_settlement / s.footing_velocity;
    const double t_loading = static_cast<double>(static_cast<std::int64_t>(cycle) - s.settle_cycles) * dt;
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
}

void LoadingSchedule::load(std::istream& i) {
  footing_velocity_ = get<double>(i);
  settlement_ = get<double>(i);
  loading_ = get<std::uint8_t>(i) != 0;
  held_cycles_ = get<std::int64_t>(i);
}

}  // namespace demfdm::fdm_coupled
