// The engine refuses a fixed step above the critical one, and detects instability (overlap, non-finite state,
// energy growth, motion frequency) with a diagnostic naming the cycle, the entity and the quantity.
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "demfdm/dem/instability_error.hpp"
#include "demfdm/dem/model.hpp"
#include "demfdm/dem/random_stream.hpp"
#include "test_assemblies.hpp"

namespace demfdm::dem {
namespace {

Model packed_model() {
  ModelSettings s;
  Model m(s, {testing::gravel(0.5)}, {testing::steel(0.3)});
  testing::add_box(m, 0.1);
  testing::add_packing(m, 0.1, 9, 0.2);
  return m;
}

TEST(StabilityGuard, FixedStepAboveCriticalIsRefused) {
  Model m = packed_model();
  const double critical = m.critical_timestep();
  ASSERT_GT(critical, 0.0);
  m.settings().timestep = 1.5 * critical;
  try {
    m.cycle();
    FAIL() << "a step of 1.5 x critical was accepted";
  } catch (const TimestepRefusedError& e) {
    EXPECT_DOUBLE_EQ(e.requested(), 1.5 * critical);
    EXPECT_NE(std::string(e.what()).find("force_timestep"), std::string::npos) << e.what();
  }
  m.settings().timestep = 0.9 * critical;
  EXPECT_NO_THROW(m.run(10));
}

// Critical step of a single disk-disk contact pair, against the mass-spring formula it is built on.
TEST(StabilityGuard, CriticalStepMatchesMassSpringEstimate) {
  ModelSettings s;
  BallMaterial b = testing::gravel(0.5);
  Model m(s, {b}, {});
  m.add_ball(0.0, 0.0, 0.005);
  m.add_ball(0.0101, 0.0, 0.005);
  const double mass = m.balls().mass[0];
  const double k_sum = 0.5 * b.kn + 0.5 * b.ks;  // one contact, ball stiffnesses in series
  const double translational = std::sqrt(mass / k_sum);
  const double rotational = std::sqrt(0.5 * mass * 0.005 * 0.005 / (0.5 * b.ks * 0.005 * 0.005));
  EXPECT_DOUBLE_EQ(m.critical_timestep(), std::min(translational, rotational));
}

TEST(StabilityGuard, ForcedLargeStepIsDetectedAsInstability) {
  Model m = packed_model();
  m.settings().timestep = 4.0 * m.critical_timestep();
  m.settings().force_timestep = true;
  try {
    m.run(20000);
    FAIL() << "an unstable run went on silently";
  } catch (const InstabilityError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("instability at cycle " + std::to_string(e.cycle())), std::string::npos) << what;
    EXPECT_FALSE(e.entity().empty());
    EXPECT_GT(e.value(), e.limit());
    EXPECT_LT(e.cycle(), 20000u);
  }
}

// A triangular lattice of 33 balls pressed into a box (every contact persists under small motion) with PFC's
// local damping 0.7, set moving by a small random velocity, stepped at `factor` x the critical-step estimate.
Model lattice_at(double factor) {
  ModelSettings s;
  s.force_timestep = true;
  Model m(s, {testing::gravel(0.5)}, {testing::steel(0.3)});
  testing::add_pressed_lattice(m, 6, 6, 0.005, 0.005);
  RandomStream random(3);
  for (std::size_t i = 0; i < m.balls().size(); ++i) {
    m.balls().vx[i] = random.uniform(-1e-4, 1e-4);
    m.balls().vy[i] = random.uniform(-1e-4, 1e-4);
  }
  m.settings().timestep = factor * m.critical_timestep();
  return m;
}

TEST(StabilityGuard, StepBeyondCriticalIsStoppedByTheMotionFrequency) {
  // At twice the estimate (the coupled cell's time_step_safety 4) the lattice's highest mode is beyond the
  // central-difference limit: its velocities flip every cycle with overlaps still far below the overlap limit,
  // and the first check (cycle 100) finds a ball whose motion has (omega dt)^2 above 2.
  Model m = lattice_at(2.0);
  try {
    m.run(3000);
    FAIL() << "a lattice at twice the critical step went on";
  } catch (const InstabilityError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.cycle(), 100u) << what;
    EXPECT_EQ(e.quantity(), "(omega dt)^2 of its motion") << what;
    EXPECT_EQ(e.entity_kind(), "ball");
    ASSERT_TRUE(e.entity_index().has_value());
    EXPECT_NE(m.index_of(static_cast<std::uint32_t>(*e.entity_index())), Model::npos);
    EXPECT_DOUBLE_EQ(e.limit(), 2.0);
    EXPECT_GT(e.value(), 2.0);
    EXPECT_LE(e.value(), 4.0);  // the measure's bound: a velocity reversing every cycle
    EXPECT_EQ(what.rfind("instability at cycle 100: ball " + std::to_string(*e.entity_index()) +
                             " (omega dt)^2 of its motion ",
                         0),
              0u)
        << what;
    EXPECT_NE(what.find("over cycles 90-100"), std::string::npos) << what;
    EXPECT_LT(m.last_cycle().max_overlap_ratio, 0.05);  // no other detector was near firing
  }
}

TEST(StabilityGuard, StepAtOrBelowTheCriticalEstimateDoesNotTrip) {
  for (double factor : {0.8, 1.0}) {
    Model m = lattice_at(factor);
    EXPECT_NO_THROW(m.run(3000)) << factor << " x the critical estimate";
    EXPECT_EQ(m.cycle_count(), 3000u);
  }
}

TEST(StabilityGuard, OverlapBeyondLimitNamesBothBalls) {
  ModelSettings s;
  Model m(s, {testing::gravel(0.5)}, {});
  m.add_ball(0.0, 0.0, 0.01);
  m.add_ball(0.0185, 0.0, 0.01);  // overlap 0.0015 = 0.15 of the radius
  try {
    m.cycle();
    FAIL() << "overlap ratio 0.15 > 0.1 was accepted";
  } catch (const InstabilityError& e) {
    EXPECT_EQ(e.quantity(), "overlap ratio");
    EXPECT_NEAR(e.value(), 0.15, 1e-9);
    EXPECT_EQ(std::string(e.what()), "instability at cycle 1: ball 0 overlap ratio 0.15 > 0.1 (contact with ball 1)");
  }
}

TEST(StabilityGuard, NonFiniteStateIsDetected) {
  Model m = packed_model();
  m.balls().vx[3] = std::numeric_limits<double>::quiet_NaN();
  const std::uint64_t next_cycle = m.cycle_count() + 1;
  try {
    m.cycle();
    FAIL() << "NaN velocity went on silently";
  } catch (const InstabilityError& e) {
    // Within the cycle the NaN reaches the ball's contact partners too; the first non-finite ball is named.
    EXPECT_EQ(e.entity().rfind("ball ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("is not finite"), std::string::npos) << e.what();
    EXPECT_EQ(e.cycle(), next_cycle);
  }
}

TEST(StabilityGuard, EnergyGrowthWithoutWorkIsDetected) {
  // Energy injected by hand between checks, with no gravity and still walls, must be flagged.
  ModelSettings s;
  s.stability_check_interval = 10;
  s.local_damping = 0.0;
  Model m(s, {testing::gravel(0.5)}, {testing::steel(0.3)});
  testing::add_box(m, 0.2);
  testing::add_gas(m, 4, 0.2, 0.1, 3);
  m.run(10);  // first check sets the reference
  for (double& v : m.balls().vx) v *= 3.0;  // not through invalidate_neighbours(): the model cannot know
  try {
    m.run(10);
    FAIL() << "kinetic energy grew ninefold without external work";
  } catch (const InstabilityError& e) {
    EXPECT_EQ(e.entity(), "assembly");
    EXPECT_EQ(e.cycle(), 20u);
  }
}

}  // namespace
}  // namespace demfdm::dem
