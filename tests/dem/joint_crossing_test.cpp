// A ball crossing the joints of a wall chain must feel no force jump: closest-feature contacts (edge vs vertex,
// vertex only when not shadowed by an adjacent edge) and shear history carried over to the next segment.
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "demfdm/dem/model.hpp"

namespace demfdm::dem {
namespace {

constexpr double kRadius = 0.01;
constexpr double kGravity = 9.81;

struct Trace {
  double max_normal_step = 0.0;  // largest change of the wall force magnitude between two cycles (N)
  double max_shear_step = 0.0;
  double max_normal_deviation = 0.0;  // largest |Fn - reference|
  int min_contacts = 1 << 30, max_contacts = 0;
  double final_shear = 0.0;
  double mg = 0.0;
};

// Chain of segments through the given nodes; the ball starts resting on the first segment at equilibrium overlap.
Model make_chain(const std::vector<double>& xs, const std::vector<double>& ys, double mu, double beta) {
  ModelSettings s;
  s.local_damping = 0.0;
  s.gravity_y = -kGravity;
  s.features.viscous = beta > 0.0;
  s.features.shear = mu > 0.0;
  s.stability_check_interval = 0;
  BallMaterial ball;
  ball.density = 1000.0;
  WallMaterial wall;
  wall.kn = 1e6;
  wall.ks = 1e6;
  wall.friction = mu;
  wall.damping_ratio_normal = beta;
  wall.damping_ratio_shear = beta;
  Model m(s, {ball}, {wall});
  std::vector<std::pair<std::uint32_t, std::uint32_t>> segments;
  for (std::uint32_t k = 0; k + 1 < xs.size(); ++k) segments.emplace_back(k, k + 1);
  m.add_wall("chain", xs, ys, segments);
  return m;
}

// Places the ball on segment 0 at parameter t0 with equilibrium normal overlap, moving along it at `speed`,
// rolling (omega = -speed / r) when `rolling`.
void place_on_first_segment(Model& m, double t0, double speed, bool rolling) {
  const WallNodes& nd = m.walls().nodes;
  const double ex = nd.x[1] - nd.x[0], ey = nd.y[1] - nd.y[0];
  const double len = std::hypot(ex, ey);
  const double tx = ex / len, ty = ey / len, nx = -ty, ny = tx;  // normal pointing up
  const double mass = 1000.0 * std::numbers::pi * kRadius * kRadius;
  const double overlap = mass * kGravity * ny / 1e6;
  const double px = nd.x[0] + t0 * ex, py = nd.y[0] + t0 * ey;
  m.add_ball(px + (kRadius - overlap) * nx, py + (kRadius - overlap) * ny, kRadius);
  m.balls().vx[0] = speed * tx;
  m.balls().vy[0] = speed * ty;
  if (rolling) m.balls().omega[0] = -speed / kRadius;
}

Trace run_until(Model& m, double x_end, double dt, double reference_normal) {
  Trace tr;
  tr.mg = m.balls().mass[0] * kGravity;
  double last_fn = -1.0, last_fs = 0.0;
  for (int c = 0; c < 2'000'000 && m.balls().x[0] < x_end; ++c) {
    m.cycle(dt);
    const WallContactList& wc = m.wall_contacts();
    double fx = 0.0, fy = 0.0, fs = 0.0;
    for (std::size_t k = 0; k < wc.size(); ++k) {
      fx += wc.normal_force[k] * wc.normal_x[k] - wc.shear_force[k] * wc.normal_y[k];
      fy += wc.normal_force[k] * wc.normal_y[k] + wc.shear_force[k] * wc.normal_x[k];
      fs += wc.shear_force[k];
    }
    const double fmag = std::hypot(fx, fy);
    const int n = static_cast<int>(wc.size());
    tr.min_contacts = std::min(tr.min_contacts, n);
    tr.max_contacts = std::max(tr.max_contacts, n);
    if (last_fn >= 0.0) {
      tr.max_normal_step = std::max(tr.max_normal_step, std::fabs(fmag - last_fn));
      tr.max_shear_step = std::max(tr.max_shear_step, std::fabs(fs - last_fs));
    }
    if (reference_normal > 0.0) tr.max_normal_deviation = std::max(tr.max_normal_deviation, std::fabs(fmag - reference_normal));
    last_fn = fmag;
    last_fs = fs;
    tr.final_shear = fs;
  }
  EXPECT_GE(m.balls().x[0], x_end) << "ball did not reach the end of the chain";
  return tr;
}

// Frictionless slide over four collinear segments: the contact force must stay m g to round-off, one contact.
TEST(JointCrossing, CollinearSlideHasNoForceJump) {
  Model m = make_chain({-0.1, -0.05, 0.0, 0.05, 0.1}, {0.0, 0.0, 0.0, 0.0, 0.0}, 0.0, 0.0);
  place_on_first_segment(m, 0.1, 0.5, false);
  const double mg = m.balls().mass[0] * kGravity;
  const Trace tr = run_until(m, 0.09, 1e-5, mg);
  EXPECT_LT(tr.max_normal_deviation / mg, 1e-9);
  EXPECT_EQ(tr.min_contacts, 1);
  EXPECT_EQ(tr.max_contacts, 1);
  // Per-segment reaction: the segment under the ball carries -m g and the moment about its midpoint.
  const WallSystem& w = m.walls();
  double sum_fy = 0.0;
  for (std::size_t s = 0; s < w.segment_count(); ++s) sum_fy += w.force_y[s];
  EXPECT_NEAR(sum_fy / mg, -1.0, 1e-9);
  const std::size_t s_last = w.segment_count() - 1;
  const double x_mid = 0.5 * (w.nodes.x[w.node_a[s_last]] + w.nodes.x[w.node_b[s_last]]);
  const double x_contact = m.wall_contacts().point_x[0];
  EXPECT_NEAR(w.force_y[s_last] / -mg, 1.0, 1e-9);
  EXPECT_NEAR(w.moment[s_last], (x_contact - x_mid) * w.force_y[s_last], 1e-12);
}

// Rolling down a collinear 10 degree slope of several segments with friction and damping: the shear history
// must carry over at each joint, so the shear force stays at its rolling value m g sin(theta) / 3.
TEST(JointCrossing, CollinearRollingKeepsShearHistory) {
  const double theta = 10.0 * std::numbers::pi / 180.0;
  std::vector<double> xs, ys;
  for (int k = 0; k <= 5; ++k) {
    xs.push_back(-0.05 + 0.02 * k * std::cos(theta));
    ys.push_back(-0.02 * k * std::sin(theta));
  }
  Model m = make_chain(xs, ys, 0.5, 0.7);
  place_on_first_segment(m, 0.3, 0.3, true);
  const double mg = m.balls().mass[0] * kGravity;
  const Trace tr = run_until(m, xs.back() - 0.005, 2e-6, 0.0);
  const double rolling_shear = mg * std::sin(theta) / 3.0;
  std::printf("collinear rolling: max shear step %.3g mg, final shear %.6g (expected %.6g)\n",
              tr.max_shear_step / mg, std::fabs(tr.final_shear), rolling_shear);
  EXPECT_NEAR(std::fabs(tr.final_shear) / rolling_shear, 1.0, 1e-3);
  EXPECT_LT(tr.max_shear_step / mg, 1e-3);  // a lost history would drop the shear by 0.058 m g at once
  EXPECT_LT(tr.max_normal_step / mg, 1e-3);
  EXPECT_EQ(tr.min_contacts, 1);
  EXPECT_EQ(tr.max_contacts, 1);
}

// Rolling over convex and concave kinks of 2 degrees: the force follows the geometry but never jumps
// (a double-counted or missed contact would change it by about m g in one cycle).
TEST(JointCrossing, KinkedChainHasNoForceJump) {
  const double kink = 2.0 * std::numbers::pi / 180.0;
  const std::vector<double> angles = {0.0, kink, 0.0, -kink, -2.0 * kink, -kink};
  std::vector<double> xs{-0.05}, ys{0.0};
  for (double a : angles) {
    xs.push_back(xs.back() + 0.02 * std::cos(a));
    ys.push_back(ys.back() + 0.02 * std::sin(a));
  }
  Model m = make_chain(xs, ys, 0.5, 0.0);
  place_on_first_segment(m, 0.3, 0.1, true);
  const double mg = m.balls().mass[0] * kGravity;
  const Trace tr = run_until(m, xs.back() - 0.005, 2e-6, 0.0);
  std::printf("kinked: max force step %.3g mg, max shear step %.3g mg\n", tr.max_normal_step / mg,
              tr.max_shear_step / mg);
  EXPECT_LT(tr.max_normal_step / mg, 0.01);
  EXPECT_LT(tr.max_shear_step / mg, 0.01);
  EXPECT_GE(tr.min_contacts, 1);
}

}  // namespace
}  // namespace demfdm::dem
