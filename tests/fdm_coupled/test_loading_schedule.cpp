// The footing's programme (loading_schedule.hpp) against its closed form: s(t) = v t^2 / (2 t_r) over the
// ramp (t_r = 2 s_r / v), v (t - t_r / 2) after it, the target landed on exactly, then held.
#include <gtest/gtest.h>

#include <cmath>

#include "demfdm/fdm_coupled/loading_schedule.hpp"

namespace demfdm::fdm_coupled {
namespace {

fdm_config::LoadingSettings settings() {
  fdm_config::LoadingSettings s;
  s.target_settlement = 0.01;
  s.footing_velocity = 0.05;
  s.ramp_settlement = 0.002;
  s.settle_cycles = 10;
  s.hold_cycles = 7;
  return s;
}

TEST(loading_schedule, settles_ramps_loads_lands_on_the_target_and_holds) {
  const auto s = settings();
  const double dt = 1.0e-4, v = s.footing_velocity, t_ramp = 2.0 * s.ramp_settlement / v;
  LoadingSchedule schedule(s);
  std::uint64_t cycle = 0, held = 0;
  bool reached = false;
  while (const auto velocity = schedule.velocity(cycle + 1, dt)) {
    ++cycle;
    ASSERT_GE(*velocity, 0.0);
    ASSERT_LE(*velocity, v);
    schedule.advance(*velocity, dt);
    const double s_now = schedule.settlement();
    if (cycle <= static_cast<std::uint64_t>(s.settle_cycles)) {
      EXPECT_EQ(*velocity, 0.0) << cycle;
      EXPECT_FALSE(schedule.loading());
      continue;
    }
    if (reached) {
      EXPECT_EQ(*velocity, 0.0);
      ++held;
      continue;
    }
    // Time since loading began, at the end of this cycle; the discrete sum trails the integral by at most
    // half a cycle's travel at full speed.
    const double t = static_cast<double>(cycle - static_cast<std::uint64_t>(s.settle_cycles)) * dt;
    const double closed = t < t_ramp ? v * t * t / (2.0 * t_ramp) : v * (t - 0.5 * t_ramp);
    if (s_now < s.target_settlement - 1e-15) {
      EXPECT_TRUE(schedule.loading());
      EXPECT_NEAR(s_now, closed, 0.5 * v * dt + 1e-15) << "cycle " << cycle;  // + rounding of the sum
    } else {
      reached = true;
      EXPECT_NEAR(s_now, s.target_settlement, 1e-15);
    }
  }
  EXPECT_TRUE(reached);
  EXPECT_EQ(held, static_cast<std::uint64_t>(s.hold_cycles));
  EXPECT_TRUE(schedule.held_to_the_end());
  // About target / v + t_ramp / 2 of loading: within two cycles.
  const double loading_time = s.target_settlement / v + 0.5 * t_ramp;
  EXPECT_NEAR(static_cast<double>(cycle - s.settle_cycles - s.hold_cycles) * dt, loading_time, 2.0 * dt);
}

TEST(loading_schedule, without_a_ramp_the_footing_starts_at_full_speed) {
  auto s = settings();
  s.ramp_settlement = 0.0;
  s.settle_cycles = 0;
  LoadingSchedule schedule(s);
  EXPECT_EQ(*schedule.velocity(1, 1.0e-4), s.footing_velocity);
}

// loading.start_ratio_limit: the start ends in the cycle after both ratios are first noted below the limit with
// the plate seated, not before the bore's release is over, and at settle_cycles at the latest (then not
// converged); loading then begins at once (its ramp counted from there).
fdm_config::LoadingSettings start_settings(std::int64_t settle_cycles) {
  auto s = settings();
  s.settle_cycles = settle_cycles;
  s.release_cycles = 10;
  s.start_ratio_limit = 1.0e-4;
  return s;
}

TEST(loading_schedule, the_start_ends_on_equilibrium_after_the_release) {
  const auto s = start_settings(100);
  LoadingSchedule schedule(s);
  const double dt = 1.0e-4;
  for (std::uint64_t c = 1; c <= 40; ++c) {
    const auto v = schedule.velocity(c, dt);
    ASSERT_TRUE(v);
    EXPECT_EQ(*v, 0.0) << c;
    EXPECT_FALSE(schedule.loading()) << c;
    schedule.advance(*v, dt);
    if (c == 5) schedule.note_equilibrium(c, 1e-5, 1e-5, true);    // inside the release: does not count
    if (c == 12) schedule.note_equilibrium(c, 1e-5, 1e-5, false);  // not seated
    if (c == 20) schedule.note_equilibrium(c, 1e-5, 2e-4, true);   // the DEM side not yet
    if (c == 30) schedule.note_equilibrium(c, 0.0, 1e-5, true);    // a ratio not measured
    if (c == 40) schedule.note_equilibrium(c, 1e-5, 1e-5, true);
  }
  EXPECT_EQ(schedule.start_cycles(), -1);
  EXPECT_GT(*schedule.velocity(41, dt), 0.0);
  EXPECT_TRUE(schedule.loading());
  EXPECT_EQ(schedule.start_cycles(), 40);
  EXPECT_TRUE(schedule.start_converged());
  // The ramp from the start's end: after one cycle v t / t_ramp.
  const double t_ramp = 2.0 * s.ramp_settlement / s.footing_velocity;
  EXPECT_NEAR(schedule.footing_velocity(), s.footing_velocity * dt / t_ramp, 1e-15);
}

TEST(loading_schedule, a_start_that_never_settles_ends_at_settle_cycles_unconverged) {
  LoadingSchedule schedule(start_settings(50));
  for (std::uint64_t c = 1; c <= 50; ++c) {
    EXPECT_EQ(*schedule.velocity(c, 1.0e-4), 0.0);
    schedule.note_equilibrium(c, 1e-3, 1e-3, true);
  }
  EXPECT_GT(*schedule.velocity(51, 1.0e-4), 0.0);
  EXPECT_EQ(schedule.start_cycles(), 50);
  EXPECT_FALSE(schedule.start_converged());
}

TEST(loading_schedule, checkpoint_state_round_trips) {
  const auto s = settings();
  LoadingSchedule a(s), b(s);
  for (std::uint64_t c = 1; c <= 500; ++c) a.advance(*a.velocity(c, 1.0e-4), 1.0e-4);
  std::stringstream state;
  a.save(state);
  b.load(state);
  EXPECT_EQ(b.settlement(), a.settlement());
  EXPECT_EQ(b.footing_velocity(), a.footing_velocity());
  EXPECT_EQ(*b.velocity(501, 1.0e-4), *a.velocity(501, 1.0e-4));
}

}  // namespace
}  // namespace demfdm::fdm_coupled
