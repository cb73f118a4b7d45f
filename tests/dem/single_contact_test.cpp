// Single contacts against the closed forms of VERIFICATION.md (2D analogues of Chung & Ooi 2011):
// duration and restitution of a normal impact without damping, with viscous damping and with local damping,
// each disk–disk and disk–wall; oblique impact in gross sliding.
#include <cmath>
#include <cstdio>
#include <string>
#include <numbers>

#include <gtest/gtest.h>

#include "demfdm/dem/contact_closed_forms.hpp"
#include "demfdm/dem/model.hpp"

namespace demfdm::dem {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRadius = 0.01;
constexpr double kDensity = 1000.0;

struct ImpactOutcome {
  double duration = 0.0;      // from overlap zero-crossings, linearly interpolated between cycles
  double restitution = 0.0;   // -(relative normal velocity after) / (before)
  double max_overlap = 0.0;
  double tangential_change = 0.0;  // wall case: change of the ball's x velocity
  double spin_after = 0.0;
};

double mass_of(double r) { return kDensity * kPi * r * r; }

// Overlap of the current configuration: disk–disk (two balls) or disk–wall (ball over the wall y = 0).
double overlap_now(const Model& m, bool with_wall) {
  const BallState& b = m.balls();
  if (with_wall) return b.radius[0] - b.y[0];
  const double d = std::hypot(b.x[1] - b.x[0], b.y[1] - b.y[0]);
  return b.radius[0] + b.radius[1] - d;
}

// Runs until the contact has opened again; interpolates the overlap zero-crossings in time.
ImpactOutcome run_impact(Model& m, bool with_wall, double dt, double approach_speed) {
  ImpactOutcome out;
  double previous = overlap_now(m, with_wall);
  double t_start = -1.0, t_end = -1.0;
  const double vx0 = m.balls().vx[0];
  for (int c = 0; c < 10'000'000 && t_end < 0.0; ++c) {
    m.cycle(dt);
    const double now = overlap_now(m, with_wall);
    out.max_overlap = std::max(out.max_overlap, now);
    const double t = m.time();
    if (previous <= 0.0 && now > 0.0 && t_start < 0.0) t_start = t - dt * now / (now - previous);
    if (previous > 0.0 && now <= 0.0 && t_start >= 0.0) t_end = t - dt * now / (now - previous);
    previous = now;
  }
  out.duration = t_end - t_start;
  const BallState& b = m.balls();
  if (with_wall) {
    out.restitution = b.vy[0] / approach_speed;
    out.tangential_change = b.vx[0] - vx0;
    out.spin_after = b.omega[0];
  } else {
    const std::size_t i = m.index_of(0), j = m.index_of(1);
    out.restitution = (b.vx[j] - b.vx[i]) / approach_speed;
  }
  return out;
}

struct Case {
  double beta = 0.0;   // viscous normal damping ratio
  double alpha = 0.0;  // local damping
  double mu = 0.0;
};

Model disk_disk(const Case& c, double k_contact) {
  ModelSettings s;
  s.local_damping = c.alpha;
  s.stability_check_interval = 0;
  s.features.viscous = c.beta > 0.0;
  BallMaterial ball;
  ball.density = kDensity;
  ball.kn = 2.0 * k_contact;  // two equal balls in series give k_contact
  ball.ks = 2.0 * k_contact;
  ball.friction = c.mu;
  ball.damping_ratio_normal = c.beta;
  Model m(s, {ball}, {});
  return m;
}

Model disk_wall(const Case& c, double k_contact) {
  ModelSettings s;
  s.local_damping = c.alpha;
  s.stability_check_interval = 0;
  s.features.viscous = c.beta > 0.0;
  BallMaterial ball;
  ball.density = kDensity;
  WallMaterial wall;
  wall.kn = k_contact;
  wall.ks = k_contact;
  wall.friction = c.mu;
  wall.damping_ratio_normal = c.beta;
  Model m(s, {ball}, {wall});
  m.add_wall("floor", {-1.0, 1.0}, {0.0, 0.0}, {{0u, 1u}});
  return m;
}

// VERIFICATION.md's closed forms (contact_closed_forms.hpp).
double expected_duration(const Case& c, double omega) { return impact_contact_duration(omega, c.beta, c.alpha); }
double expected_restitution(const Case& c) { return impact_restitution(c.beta, c.alpha); }

// dt = t_c / kStepsPerContact. Duration error: the leapfrog phase error (omega dt)^2 / 24 plus the
// interpolated crossings, O(dt^2); with velocity-dependent forces (dashpot, sign of v) evaluated at t - dt/2 the
// error is O(omega dt).
constexpr double kStepsPerContact = 5000.0;

// Tolerances are given as multiples of omega dt (first-order terms) so they say how the error scales.
void check_normal_impact(const Case& c, bool with_wall, double tol_duration, double tol_restitution) {
  const double k = 1e6;
  const double m = mass_of(kRadius);
  const double mstar = with_wall ? m : 0.5 * m;
  const double omega = std::sqrt(k / mstar);
  const double tc = expected_duration(c, omega);
  const double dt = tc / kStepsPerContact;
  const double v0 = 1.0;  // approach speed
  Model model = with_wall ? disk_wall(c, k) : disk_disk(c, k);
  if (with_wall) {
    model.add_ball(0.0, kRadius + 0.3 * v0 * dt, kRadius);
    model.balls().vy[0] = -v0;
  } else {
    model.add_ball(-kRadius - 0.3 * v0 * dt, 0.0, kRadius);
    model.add_ball(kRadius + 0.3 * v0 * dt, 0.0, kRadius);
    model.balls().vx[0] = 0.5 * v0;
    model.balls().vx[1] = -0.5 * v0;
  }
  const ImpactOutcome out = run_impact(model, with_wall, dt, v0);
  const double odt = omega * dt;
  tol_duration *= odt;
  tol_restitution *= odt;
  testing::Test::RecordProperty("duration_error", std::to_string(out.duration / tc - 1.0));
  testing::Test::RecordProperty("restitution_error", std::to_string(out.restitution / expected_restitution(c) - 1.0));
  std::printf("omega dt %.3g: duration error %.3g, restitution error %.3g\n", odt, out.duration / tc - 1.0,
              out.restitution / expected_restitution(c) - 1.0);
  EXPECT_NEAR(out.duration / tc, 1.0, tol_duration) << "duration " << out.duration << " expected " << tc;
  EXPECT_NEAR(out.restitution / expected_restitution(c), 1.0, tol_restitution)
      << "restitution " << out.restitution << " expected " << expected_restitution(c);
  if (c.alpha == 0.0 && c.beta == 0.0) {
    EXPECT_NEAR(out.max_overlap / (v0 / omega), 1.0, 1e-6) << "peak overlap";
  }
}

// Undamped: errors are second order, so a bound of 0.01 omega dt (6e-6 here) is already tight.
TEST(SingleContact, UndampedDiskDisk) { check_normal_impact({}, false, 0.01, 0.01); }
TEST(SingleContact, UndampedDiskWall) { check_normal_impact({}, true, 0.01, 0.01); }
// Damped: velocity-dependent forces lag half a step, a first-order error; bounded by omega dt.
TEST(SingleContact, ViscousDiskDisk) { check_normal_impact({.beta = 0.3}, false, 1.0, 1.0); }
TEST(SingleContact, ViscousDiskWall) { check_normal_impact({.beta = 0.3}, true, 1.0, 1.0); }
TEST(SingleContact, LocalDampingDiskDisk) { check_normal_impact({.alpha = 0.3}, false, 1.0, 1.0); }
TEST(SingleContact, LocalDampingDiskWall) { check_normal_impact({.alpha = 0.3}, true, 1.0, 1.0); }

// Oblique impact on a wall in gross sliding: delta v_t = mu (1 + e) v_n, omega = 2 mu (1 + e) v_n / r.
TEST(SingleContact, ObliqueImpactGrossSliding) {
  const double k = 1e9;  // stiff, so the lever arm r - overlap stays within 0.2 % of r
  const double mu = 0.3, vn = 1.0;
  const double vt = 2.0 * 3.0 * mu * (1.0 + 1.0) * vn;  // twice the gross-sliding threshold 3 mu (1 + e)
  const Case c{.mu = mu};
  Model model = disk_wall(c, k);
  const double m = mass_of(kRadius);
  const double omega_n = std::sqrt(k / m);
  const double dt = kPi / omega_n / kStepsPerContact;
  model.add_ball(0.0, kRadius + 0.3 * vn * dt, kRadius);
  model.balls().vx[0] = vt;
  model.balls().vy[0] = -vn;
  const ImpactOutcome out = run_impact(model, true, dt, vn);
  const double peak_lever_error = out.max_overlap / kRadius;
  std::printf("oblique: dvt error %.3g, spin error %.3g, peak overlap / r %.3g\n",
              out.tangential_change / (-mu * 2.0 * vn) - 1.0, out.spin_after / (-2.0 * mu * 2.0 * vn / kRadius) - 1.0,
              peak_lever_error);
  EXPECT_NEAR(out.restitution, 1.0, 1e-6);
  EXPECT_NEAR(out.tangential_change / (-mu * 2.0 * vn), 1.0, 1e-3) << out.tangential_change;
  // The ball spins clockwise (negative) when it slides in +x on the floor.
  const double expected_spin = -2.0 * mu * 2.0 * vn / kRadius;
  EXPECT_NEAR(out.spin_after / expected_spin, 1.0, peak_lever_error + 1e-3) << out.spin_after;
  EXPECT_GT(out.spin_after / expected_spin, 1.0 - peak_lever_error - 1e-3);
}

}  // namespace
}  // namespace demfdm::dem
