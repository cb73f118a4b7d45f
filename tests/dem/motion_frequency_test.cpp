// The motion-frequency measure (motion_frequency.hpp) against its closed forms: a sampled harmonic gives
// 4 sin^2(theta / 2), a velocity that reverses every step 4, a steady one 0; one grain oscillating between two
// walls under the central-difference scheme gives (omega dt)^2 with omega^2 = 2 kn / m.
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "demfdm/dem/model.hpp"
#include "demfdm/dem/motion_frequency.hpp"

namespace demfdm::dem {
namespace {

constexpr double kPi = std::numbers::pi;

BallState balls_at_rest(std::size_t n) {
  BallState b;
  for (std::size_t i = 0; i < n; ++i) append_ball(b, static_cast<std::uint32_t>(i), 0.0, 0.0, 0.01, 2650.0, 1.0, 1.0, 0);
  return b;
}

// Samples v(n) = velocity(n) of ball 0 (in x and y) for n = 0 ... increments.
template <typename Velocity>
MotionFrequencyWindow sampled(BallState& b, int increments, Velocity velocity) {
  MotionFrequencyWindow w;
  for (int n = 0; n <= increments; ++n) {
    b.vx[0] = velocity(n);
    b.vy[0] = -0.5 * velocity(n);
    sample_motion_frequency(b, true, w);
  }
  return w;
}

TEST(MotionFrequency, SampledHarmonicGivesFourSineSquaredOfHalfTheStepAngle) {
  // Over whole periods the sums are exact: q = 4 sin^2(theta / 2), the (omega dt)^2 of the scheme's mode.
  for (int period : {5, 8, 20}) {
    const double theta = 2.0 * kPi / period;
    BallState b = balls_at_rest(1);
    const MotionFrequencyWindow w = sampled(b, 2 * period, [&](int n) { return 0.3 * std::cos(theta * n + 0.4); });
    const MotionFrequencyPeak peak = highest_motion_frequency(w, 0.1);
    ASSERT_EQ(peak.ball, 0u);
    EXPECT_NEAR(peak.omega_dt_squared, 4.0 * std::pow(std::sin(0.5 * theta), 2), 1e-12) << "period " << period;
  }
}

TEST(MotionFrequency, ReversalEveryStepGivesFourAndSteadyMotionZero) {
  BallState b = balls_at_rest(1);
  MotionFrequencyWindow w = sampled(b, 10, [](int n) { return n % 2 == 0 ? 1e-3 : -1e-3; });
  EXPECT_DOUBLE_EQ(highest_motion_frequency(w, 0.1).omega_dt_squared, 4.0);
  w = sampled(b, 10, [](int) { return 2.0; });
  EXPECT_DOUBLE_EQ(highest_motion_frequency(w, 0.1).omega_dt_squared, 0.0);
  // Spin counts with the moment of inertia: a disk spinning back and forth at steady translation.
  w.clear();
  for (int n = 0; n <= 10; ++n) {
    b.vx[0] = 1e-3;
    b.vy[0] = 0.0;
    b.omega[0] = (n % 2 == 0 ? 1.0 : -1.0) * 1e-3 / 0.01;
    sample_motion_frequency(b, true, w);
  }
  // m |dw|^2 I = m r^2 / 2 (2 w)^2 per step against m v^2 + I w^2: 4 (I w^2) / (m v^2 + I w^2) = 4 / 3.
  EXPECT_NEAR(highest_motion_frequency(w, 0.1).omega_dt_squared, 4.0 / 3.0, 1e-12);
}

TEST(MotionFrequency, BallsWithLittleKineticEnergyAreNotJudged) {
  // Ball 1 reverses every step but carries a millionth of ball 0's (steady) energy: ball 0 is the peak.
  BallState b = balls_at_rest(2);
  MotionFrequencyWindow w;
  for (int n = 0; n <= 10; ++n) {
    b.vx[0] = 1.0;
    b.vx[1] = n % 2 == 0 ? 1e-3 : -1e-3;
    sample_motion_frequency(b, true, w);
  }
  MotionFrequencyPeak peak = highest_motion_frequency(w, 0.1);
  EXPECT_EQ(peak.ball, 0u);
  EXPECT_DOUBLE_EQ(peak.omega_dt_squared, 0.0);
  peak = highest_motion_frequency(w, 0.0);  // no floor: the reversing ball is found
  EXPECT_EQ(peak.ball, 1u);
  EXPECT_DOUBLE_EQ(peak.omega_dt_squared, 4.0);
}

TEST(MotionFrequency, WindowFollowsTheBallsThroughAReorder) {
  BallState b = balls_at_rest(3);
  MotionFrequencyWindow w;
  for (int n = 0; n <= 4; ++n) {
    b.vx = {1.0, n % 2 == 0 ? 1.0 : -1.0, 0.5};
    sample_motion_frequency(b, false, w);
  }
  const std::vector<std::uint32_t> order = {2, 0, 1};
  permute_balls(b, order);
  permute_motion_frequency(w, order);
  for (int n = 5; n <= 10; ++n) {
    b.vx = {0.5, 1.0, n % 2 == 0 ? 1.0 : -1.0};  // the same balls at their new indices
    sample_motion_frequency(b, false, w);
  }
  const MotionFrequencyPeak peak = highest_motion_frequency(w, 0.1);
  EXPECT_EQ(peak.ball, 2u);
  EXPECT_DOUBLE_EQ(peak.omega_dt_squared, 4.0);
  EXPECT_EQ(w.samples, 11u);
}

TEST(MotionFrequency, GrainBetweenTwoWallsGivesOmegaDtSquared) {
  // One undamped grain pressed between two walls oscillates at omega^2 = 2 kn / m (both contacts persist); the
  // central-difference scheme keeps the sampled velocity a pure harmonic of discrete frequency omega~ with
  // 4 sin^2(omega~ dt / 2) = (omega dt)^2, so over many periods q -> (omega dt)^2.
  for (double omega_dt : {0.2, 0.8, 1.6}) {
    ModelSettings s;
    s.local_damping = 0.0;
    s.force_timestep = true;
    s.stability_check_interval = 0;
    s.features.rotation = false;
    WallMaterial wall;
    wall.kn = 1e7;
    wall.ks = 5e6;
    Model m(s, {}, {wall});
    const double r = 0.01, squeeze = 0.02 * r;
    m.add_wall("left", {0.0, 0.0}, {-1.0, 1.0}, {{0u, 1u}});
    m.add_wall("right", {2.0 * r - 2.0 * squeeze, 2.0 * r - 2.0 * squeeze}, {-1.0, 1.0}, {{0u, 1u}});
    m.add_ball(r - squeeze, 0.0, r);
    const double omega = std::sqrt(2.0 * wall.kn / m.balls().mass[0]);
    const double dt = omega_dt / omega;
    m.balls().vx[0] = 0.1 * squeeze * omega;  // amplitude a tenth of the squeeze: both contacts stay closed
    MotionFrequencyWindow w;
    for (int c = 0; c < 20000; ++c) {
      m.cycle(dt);
      sample_motion_frequency(m.balls(), false, w);
    }
    // The sum over 20000 steps of a harmonic is exact to the fraction of a period left over: ~ 1 / (steps omega dt).
    EXPECT_NEAR(highest_motion_frequency(w, 0.1).omega_dt_squared, omega_dt * omega_dt, 1e-3 * omega_dt * omega_dt)
        << "omega dt " << omega_dt;
  }
}

}  // namespace
}  // namespace demfdm::dem
