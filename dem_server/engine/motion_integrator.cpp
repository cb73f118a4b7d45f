#include "demfdm/dem/motion_integrator.hpp"

#include <algorithm>
#include <cmath>

namespace demfdm::dem {

namespace {

// sign(v) with sign(0) = 0, as in PFC's local damping; branch-free (velocity signs are unpredictable).
inline double sign_of(double v) { return static_cast<double>((v > 0.0) - (v < 0.0)); }

template <bool Rotation, bool Energy, bool Damping>
void integrate(BallState& balls, double gx, double gy, double density_scaling, double alpha, double dt,
               const NeighbourList& list, MotionResult& result) {
  const std::size_t n = balls.size();
  double* x = balls.x.data();
  double* y = balls.y.data();
  double* vx = balls.vx.data();
  double* vy = balls.vy.data();
  double* omega = balls.omega.data();
  double* fx = balls.fx.data();
  double* fy = balls.fy.data();
  double* moment = balls.moment.data();
  const double* mass = balls.mass.data();
  const double* inv_mass = balls.inv_inertial_mass.data();  // 1 / (f m): density scaling f
  const double* inv_inertia = balls.inv_inertia.data();
  const double* x0 = list.x_at_build.data();
  const double* y0 = list.y_at_build.data();
  // The acceleration the true weight m g gives the inertial mass f m (g itself when f = 1: no extra cost).
  const double body_ax = gx / density_scaling, body_ay = gy / density_scaling;
  double worst = 0.0, check = 0.0, damping = 0.0, body = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double vx0 = vx[i], vy0 = vy[i];
    double vx1, vy1, m = 0.0, damp_x = 0.0, damp_y = 0.0;
    if constexpr (Damping || Energy) {
      m = mass[i];  // the true mass: the weight, and the work gravity does
      const double force_x = fx[i] + m * gx, force_y = fy[i] + m * gy;
      if constexpr (Damping) {
        damp_x = -alpha * std::fabs(force_x) * sign_of(vx0);
        damp_y = -alpha * std::fabs(force_y) * sign_of(vy0);
      }
      vx1 = vx0 + (force_x + damp_x) * inv_mass[i] * dt;
      vy1 = vy0 + (force_y + damp_y) * inv_mass[i] * dt;
    } else {
      // Undamped: a = F / (f m) + g / f, without reading the mass array (less memory traffic on large models).
      vx1 = vx0 + (fx[i] * inv_mass[i] + body_ax) * dt;
      vy1 = vy0 + (fy[i] * inv_mass[i] + body_ay) * dt;
    }
    if constexpr (Energy) {
      const double mean_x = 0.5 * (vx0 + vx1), mean_y = 0.5 * (vy0 + vy1);
      damping -= (damp_x * mean_x + damp_y * mean_y) * dt;
      body += m * (gx * mean_x + gy * mean_y) * dt;
    }
    vx[i] = vx1;
    vy[i] = vy1;
    x[i] += vx1 * dt;
    y[i] += vy1 * dt;
    fx[i] = 0.0;
    fy[i] = 0.0;
    if constexpr (Rotation) {
      const double torque = moment[i];
      const double w0 = omega[i];
      double damp_w = 0.0;
      if constexpr (Damping) damp_w = -alpha * std::fabs(torque) * sign_of(w0);
      const double w1 = w0 + (torque + damp_w) * inv_inertia[i] * dt;
      if constexpr (Energy) damping -= damp_w * 0.5 * (w0 + w1) * dt;
      omega[i] = w1;
      check += w1;
    }
    moment[i] = 0.0;
    const double ddx = x[i] - x0[i], ddy = y[i] - y0[i];
    worst = std::max(worst, ddx * ddx + ddy * ddy);
    // Any NaN or infinity makes this sum non-finite: one test after the loop instead of one per ball.
    check += x[i] + y[i] + vx1 + vy1;
  }
  result.max_displacement_squared = worst;
  result.local_damping_dissipation = damping;
  result.body_work = body;
  result.finite = std::isfinite(check) && std::isfinite(worst);
}

}  // namespace

void integrate_motion(BallState& balls, double gravity_x, double gravity_y, double density_scaling, double alpha,
                      double dt, bool rotation, bool track_energy, const NeighbourList& list, MotionResult& result) {
  using Integrator =
      void (*)(BallState&, double, double, double, double, double, const NeighbourList&, MotionResult&);
  static constexpr Integrator kIntegrators[8] = {
      &integrate<false, false, false>, &integrate<true, false, false>, &integrate<false, true, false>,
      &integrate<true, true, false>,   &integrate<false, false, true>, &integrate<true, false, true>,
      &integrate<false, true, true>,   &integrate<true, true, true>};
  const int bits = (rotation ? 1 : 0) | (track_energy ? 2 : 0) | (alpha != 0.0 ? 4 : 0);
  kIntegrators[bits](balls, gravity_x, gravity_y, density_scaling, alpha, dt, list, result);
}

}  // namespace demfdm::dem
