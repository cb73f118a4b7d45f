#include "demfdm/dem/motion_frequency.hpp"

#include <utility>

namespace demfdm::dem {

void sample_motion_frequency(const BallState& balls, bool rotation, MotionFrequencyWindow& w) {
  const std::size_t n = balls.size();
  if (w.samples == 0 || w.last_vx.size() != n) {
    w.last_vx.assign(balls.vx.begin(), balls.vx.end());
    w.last_vy.assign(balls.vy.begin(), balls.vy.end());
    w.last_omega.assign(balls.omega.begin(), balls.omega.end());
    w.change.assign(n, 0.0);
    w.level.assign(n, 0.0);
    w.samples = 1;
    return;
  }
  const double* vx = balls.vx.data();
  const double* vy = balls.vy.data();
  const double* omega = balls.omega.data();
  const double* mass = balls.mass.data();
  const double* inv_inertia = balls.inv_inertia.data();
  double* last_vx = w.last_vx.data();
  double* last_vy = w.last_vy.data();
  double* last_omega = w.last_omega.data();
  double* change = w.change.data();
  double* level = w.level.data();
  for (std::size_t i = 0; i < n; ++i) {
    const double dvx = vx[i] - last_vx[i], dvy = vy[i] - last_vy[i];
    double c = mass[i] * (dvx * dvx + dvy * dvy);
    double l = 0.5 * mass[i] * (vx[i] * vx[i] + vy[i] * vy[i] + last_vx[i] * last_vx[i] + last_vy[i] * last_vy[i]);
    if (rotation) {
      const double inertia = 1.0 / inv_inertia[i], dw = omega[i] - last_omega[i];
      c += inertia * dw * dw;
      l += 0.5 * inertia * (omega[i] * omega[i] + last_omega[i] * last_omega[i]);
    }
    change[i] += c;
    level[i] += l;
    last_vx[i] = vx[i];
    last_vy[i] = vy[i];
    last_omega[i] = omega[i];
  }
  ++w.samples;
}

void permute_motion_frequency(MotionFrequencyWindow& w, const std::vector<std::uint32_t>& order) {
  if (w.samples == 0 || w.last_vx.size() != order.size()) {
    w.clear();
    return;
  }
  auto permute = [&order](std::vector<double>& a) {
    std::vector<double> out(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) out[k] = a[order[k]];
    a = std::move(out);
  };
  permute(w.last_vx);
  permute(w.last_vy);
  permute(w.last_omega);
  permute(w.change);
  permute(w.level);
}

MotionFrequencyPeak highest_motion_frequency(const MotionFrequencyWindow& w, double min_energy_share) {
  MotionFrequencyPeak peak;
  const std::size_t n = w.level.size();
  if (w.samples < 2 || n == 0) return peak;
  double total = 0.0;
  for (double l : w.level) total += l;
  const double floor = min_energy_share * total / static_cast<double>(n);
  if (!(total > 0.0)) return peak;
  for (std::size_t i = 0; i < n; ++i) {
    if (w.level[i] < floor || !(w.level[i] > 0.0)) continue;
    const double q = w.change[i] / w.level[i];
    if (peak.ball == static_cast<std::size_t>(-1) || q > peak.omega_dt_squared) {
      peak.omega_dt_squared = q;
      peak.ball = i;
    }
  }
  return peak;
}

}  // namespace demfdm::dem
