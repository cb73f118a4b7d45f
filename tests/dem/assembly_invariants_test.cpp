// Multi-ball invariants: energy conservation without dissipation, energy budget closure with every dissipation
// mechanism on, bitwise determinism, bitwise-identical continuation from a checkpoint.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <utility>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "demfdm/dem/model.hpp"
#include "test_assemblies.hpp"

namespace demfdm::dem {
namespace {

using testing::add_box;
using testing::add_gas;
using testing::add_packing;

using testing::RandomStream;

double mechanical_energy(const Model& m) {
  const EnergyState e = m.energy_state();
  return e.kinetic + e.strain;
}

// Energy at step n to O(dt^2): strain at x(n) plus the mean of the kinetic energies of v(n - 1/2) and
// v(n + 1/2) (the cycle's velocities are half-step ones).
double energy_across_cycle(Model& m, double dt) {
  const EnergyState before = m.energy_state();
  m.cycle(dt);
  return before.strain + 0.5 * (before.kinetic + m.energy_state().kinetic);
}

struct EnergyError {
  double worst = 0.0;  // max |E - E0| / E0
  double drift = 0.0;  // |mean over the last 10 % - mean over the first 10 %| / E0
};

EnergyError track_energy(Model& m, double dt, int cycles) {
  m.cycle(dt);  // the wall contacts (and their strain energy) are known after a first force evaluation
  const double e0 = energy_across_cycle(m, dt);
  EnergyError out;
  double early = 0.0, late = 0.0;
  int n_early = 0, n_late = 0;
  const int every = 100;
  for (int c = 1; c <= cycles; ++c) {
    if (c % every) {
      m.cycle(dt);
      continue;
    }
    const double e = energy_across_cycle(m, dt);
    out.worst = std::max(out.worst, std::fabs(e - e0) / e0);
    if (c <= cycles / 10) { early += e; ++n_early; }
    if (c > cycles - cycles / 10) { late += e; ++n_late; }
  }
  out.drift = std::fabs(late / n_late - early / n_early) / e0;
  return out;
}

ModelSettings conservative_settings() {
  ModelSettings s;
  s.local_damping = 0.0;
  s.features.shear = false;
  s.stability_check_interval = 1000;
  return s;
}

// No damping, no friction, persistent contacts (a confined packing vibrating about equilibrium): kinetic +
// strain energy stays constant within a bounded error and does not drift over 1e5 steps (symplectic leapfrog).
TEST(AssemblyInvariants, EnergyConservedWithoutDissipation) {
  Model m(conservative_settings(), {testing::gravel(0.0)}, {testing::steel(0.0)});
  testing::add_pressed_lattice(m, 12, 12, 0.005, 0.002);
  RandomStream random(4);
  for (std::size_t i = 0; i < m.balls().size(); ++i) {
    m.balls().vx[i] = random.uniform(-1e-3, 1e-3);
    m.balls().vy[i] = random.uniform(-1e-3, 1e-3);
  }
  m.settings().local_damping = 0.0;
  const double dt = 0.05 * m.critical_timestep();
  const EnergyError err = track_energy(m, dt, 100000);
  const std::uint32_t contacts_before = m.last_cycle().ball_contacts;
  std::printf("energy conservation (packing, %zu balls, %u contacts): max relative error %.3g, drift %.3g\n",
              m.balls().size(), contacts_before, err.worst, err.drift);
  EXPECT_LT(err.worst, 1e-4);
  EXPECT_LT(err.drift, 2e-5);
}

// A gas of colliding disks: each contact that opens or closes mid-step costs an O((omega dt)^2) energy error, so
// the error is second order in dt: halving dt must cut it by well over 2.
TEST(AssemblyInvariants, CollisionEnergyErrorIsSecondOrder) {
  double worst[2];
  for (int k = 0; k < 2; ++k) {
    Model m(conservative_settings(), {testing::gravel(0.0)}, {testing::steel(0.0)});
    add_box(m, 0.2);
    add_gas(m, 8, 0.2, 0.5, 7);
    const double dt = (k == 0 ? 0.1 : 0.05) * m.critical_timestep();
    worst[k] = track_energy(m, dt, k == 0 ? 20000 : 40000).worst;  // same simulated time
  }
  std::printf("gas: energy error %.3g at dt, %.3g at dt/2 (ratio %.2f)\n", worst[0], worst[1], worst[0] / worst[1]);
  EXPECT_LT(worst[0], 5e-3);
  EXPECT_GT(worst[0] / worst[1], 3.0);
}

struct BudgetOutcome {
  double residual = 0.0;  // kinetic + strain + dissipated - initial - work (J)
  double scale = 0.0;     // |wall work| + |body work| + dissipated (J)
  EnergyBudget delta;
};

// Gravity, a moving lid, friction, rolling resistance, viscous and local damping all on. One settled packing is
// generated, checkpointed and continued at two time steps over the same simulated time.
std::string budget_packing(std::size_t& lid) {
  ModelSettings s;
  s.gravity_y = -9.81;
  s.features.viscous = true;
  s.features.rolling = true;
  s.features.energy = true;
  Model m(s, {testing::gravel(0.5)}, {testing::steel(0.3)});
  add_box(m, 0.12, 0.2);
  // A lid confines the generated packing, then moves down and does work on it.
  lid = m.add_wall("lid", {-0.01, 0.13}, {0.12, 0.12}, {{0u, 1u}});
  add_packing(m, 0.12, 3);
  m.settle(1e-3, 5000);
  std::stringstream file;
  m.save(file);
  return file.str();
}

BudgetOutcome budget_run(const std::string& checkpoint, std::size_t lid, double safety_factor,
                         double density_scaling = 1.0) {
  std::stringstream file(checkpoint);
  Model m = Model::load(file);
  m.set_density_scaling(density_scaling);
  m.settings().safety_factor = safety_factor;
  m.settings().local_damping = 0.3;
  BallMaterial& ball = m.ball_materials()[0];
  ball.damping_ratio_normal = 0.2;
  ball.damping_ratio_shear = 0.1;
  ball.rolling_friction = 0.1;
  m.wall_materials()[0].damping_ratio_normal = 0.1;
  m.refresh_materials();
  m.walls().groups[lid].motion = WallMotion::kPrescribed;
  m.walls().groups[lid].velocity_y = -0.004;
  m.run(1);
  const double e0 = mechanical_energy(m);
  const EnergyBudget b0 = m.energy_budget();
  const double t_end = m.time() + 0.15;
  while (m.time() < t_end) m.cycle();
  const EnergyBudget& b = m.energy_budget();
  BudgetOutcome out;
  out.delta.friction = b.friction - b0.friction;
  out.delta.viscous = b.viscous - b0.viscous;
  out.delta.local_damping = b.local_damping - b0.local_damping;
  out.delta.wall_work = b.wall_work - b0.wall_work;
  out.delta.body_work = b.body_work - b0.body_work;
  const double dissipated = out.delta.friction + out.delta.viscous + out.delta.local_damping;
  const double work = out.delta.wall_work + out.delta.body_work;
  out.residual = mechanical_energy(m) + dissipated - e0 - work;
  out.scale = std::fabs(out.delta.wall_work) + std::fabs(out.delta.body_work) + dissipated;
  return out;
}

// The tracked budget closes: kinetic + strain + dissipated = initial + work by walls + work by gravity. Shear
// increments and dashpots use the previous half-step velocity (PFC's scheme), so the closure error is first
// order in dt: halving the step must about halve it.
TEST(AssemblyInvariants, EnergyBudgetCloses) {
  std::size_t lid = 0;
  const std::string checkpoint = budget_packing(lid);
  const BudgetOutcome a = budget_run(checkpoint, lid, 0.8);
  const BudgetOutcome b = budget_run(checkpoint, lid, 0.4);
  const EnergyBudget& d = a.delta;
  std::printf("energy budget: wall work %.4g J, body work %.4g J, friction %.4g, viscous %.4g, local %.4g; "
              "relative residual %.3g at dt, %.3g at dt/2\n", d.wall_work, d.body_work, d.friction, d.viscous,
              d.local_damping, a.residual / a.scale, b.residual / b.scale);
  EXPECT_GT(d.wall_work, 0.0);
  EXPECT_GT(d.friction, 0.0);
  EXPECT_GT(d.viscous, 0.0);
  EXPECT_GT(d.local_damping, 0.0);
  EXPECT_LT(std::fabs(a.residual) / a.scale, 5e-4);
  EXPECT_LT(std::fabs(b.residual), 0.7 * std::fabs(a.residual));
}

// Under density scaling f the budget closes with the inertial masses' kinetic energy (Model::kinetic_energy) and
// the true weight's work: the same packing and lid with f = 100. The step is 10 x longer and the lid moves 10 x
// farther per cycle, so the first-order closure error is larger than at f = 1 (measured 9e-4 against 1.2e-4),
// and it halves with the step as there.
TEST(AssemblyInvariants, EnergyBudgetClosesWithDensityScaling) {
  std::size_t lid = 0;
  const std::string checkpoint = budget_packing(lid);
  const BudgetOutcome a = budget_run(checkpoint, lid, 0.8, 100.0);
  const BudgetOutcome b = budget_run(checkpoint, lid, 0.4, 100.0);
  std::printf("energy budget, density scaling 100: wall work %.4g J, body work %.4g J, relative residual %.3g at "
              "dt, %.3g at dt/2\n", a.delta.wall_work, a.delta.body_work, a.residual / a.scale, b.residual / b.scale);
  EXPECT_GT(a.delta.wall_work, 0.0);
  EXPECT_GT(a.delta.local_damping, 0.0);
  EXPECT_LT(std::fabs(a.residual) / a.scale, 2e-3);
  EXPECT_LT(std::fabs(b.residual), 0.7 * std::fabs(a.residual));
}

ModelSettings busy_settings() {
  ModelSettings s;
  s.gravity_y = -9.81;
  s.features.viscous = true;
  s.features.rolling = true;
  return s;
}

BallMaterial busy_ball() {
  BallMaterial b = testing::gravel(0.5);
  b.damping_ratio_normal = 0.05;
  b.rolling_friction = 0.05;
  return b;
}

template <typename T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool same_state(const Model& a, const Model& b) {
  const BallState& p = a.balls();
  const BallState& q = b.balls();
  return same_bits(p.id, q.id) && same_bits(p.x, q.x) && same_bits(p.y, q.y) && same_bits(p.vx, q.vx) &&
         same_bits(p.vy, q.vy) && same_bits(p.omega, q.omega) && same_bits(a.walls().nodes.y, b.walls().nodes.y) &&
         same_bits(a.walls().force_x, b.walls().force_x) && a.cycle_count() == b.cycle_count();
}

Model busy_run(std::uint64_t seed, int cycles) {
  Model m(busy_settings(), {busy_ball()}, {testing::steel(0.4)});
  add_box(m, 0.12, 0.3);
  add_packing(m, 0.12, seed);
  m.run(static_cast<std::uint64_t>(cycles));
  return m;
}

TEST(AssemblyInvariants, TwoRunsAreBitwiseIdentical) {
  const Model a = busy_run(11, 1500);
  const Model b = busy_run(11, 1500);
  EXPECT_TRUE(same_state(a, b));
  const Model c = busy_run(12, 1500);
  EXPECT_FALSE(same_state(a, c)) << "a different seed must give a different assembly";
}

// Measuring (the unbalanced force ratio re-evaluates every force) must not change the run.
TEST(AssemblyInvariants, MeasuringDoesNotPerturbTheRun) {
  Model a = busy_run(8, 200);
  Model b = busy_run(8, 200);
  for (int k = 0; k < 20; ++k) {
    a.run(50);
    b.run(50);
    (void)b.unbalanced_force_ratio();
    (void)b.contacts();
    (void)b.energy_state();
  }
  EXPECT_TRUE(same_state(a, b));
}

// The same with the forces last (the coupled cycle): there the accumulators hold the forces the next motion
// uses, and measuring must leave them as they are.
TEST(AssemblyInvariants, MeasuringDoesNotPerturbTheForcesLastRun) {
  Model a = busy_run(8, 200);
  Model b = busy_run(8, 200);
  const double dt = a.last_cycle().timestep;
  for (int k = 0; k < 20; ++k) {
    for (int c = 0; c < 50; ++c) {
      a.cycle_forces_last(dt);
      b.cycle_forces_last(dt);
    }
    (void)b.unbalanced_force_ratio();
    (void)b.contacts();
    (void)b.energy_state();
  }
  EXPECT_TRUE(same_state(a, b));
  EXPECT_THROW(a.cycle(dt), std::logic_error) << "the pending forces would act twice";
}

// The forces-last cycle is the same sequence of phases as cycle(), begun at the force phase: from one state,
// measure_forces + N forces-last cycles equals N cycles + measure_forces, bit for bit.
TEST(AssemblyInvariants, ForcesLastIsTheSameSchemeShifted) {
  Model a = busy_run(9, 300);
  Model b = busy_run(9, 300);
  const double dt = a.last_cycle().timestep;
  for (int c = 0; c < 400; ++c) a.cycle(dt);
  a.measure_forces();
  b.measure_forces();
  for (int c = 0; c < 400; ++c) b.cycle_forces_last(dt);
  EXPECT_TRUE(same_state(a, b));
}

// Removing balls (e.g. trimming a column flush) keeps the contact histories of the pairs that remain.
TEST(AssemblyInvariants, RemovingBallsKeepsSurvivorHistories) {
  Model m = busy_run(6, 800);
  const auto history_by_ids = [](const Model& model) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, double> out;
    const ContactReport c = model.contacts();
    for (std::size_t k = 0; k < c.size(); ++k) {
      if (c.with_wall[k]) continue;
      const std::uint32_t a = model.balls().id[c.first[k]], b = model.balls().id[c.second[k]];
      out[{std::min(a, b), std::max(a, b)}] = c.shear_force[k];
    }
    return out;
  };
  const auto before = history_by_ids(m);
  double y_cut = 0.0;
  for (double y : m.balls().y) y_cut = std::max(y_cut, y);
  y_cut *= 0.5;
  std::vector<char> keep(m.balls().size());
  for (std::size_t i = 0; i < keep.size(); ++i) keep[i] = m.balls().y[i] < y_cut;
  m.remove_balls(keep);
  m.critical_timestep();  // rebuilds the neighbour list
  const auto after = history_by_ids(m);
  std::size_t compared = 0, nonzero = 0;
  for (const auto& [key, fs] : after) {
    const auto it = before.find(key);
    ASSERT_NE(it, before.end());
    EXPECT_EQ(fs, it->second);
    ++compared;
    if (fs != 0.0) ++nonzero;
  }
  EXPECT_GT(compared, 50u);
  EXPECT_GT(nonzero, 20u);
  EXPECT_LT(after.size(), before.size());
  EXPECT_NO_THROW(m.run(100));
}

TEST(AssemblyInvariants, CheckpointRestartContinuesBitwise) {
  Model a = busy_run(5, 700);
  std::stringstream file;
  a.save(file);
  a.run(900);
  Model b = Model::load(file);
  b.run(900);
  EXPECT_GT(a.neighbours().build_count, 1u);
  EXPECT_TRUE(same_state(a, b));
  EXPECT_TRUE(same_bits(a.wall_contacts().shear_force, b.wall_contacts().shear_force));
}

TEST(AssemblyInvariants, CorruptCheckpointIsRejected) {
  std::stringstream bad("not a checkpoint at all");
  EXPECT_THROW(Model::load(bad), std::runtime_error);
  Model a = busy_run(5, 10);
  std::stringstream file;
  a.save(file);
  const std::string text = file.str();
  std::stringstream truncated(text.substr(0, text.size() / 2));
  EXPECT_THROW(Model::load(truncated), std::runtime_error);
  // A corrupt array length (the ball material count, right after the magic and the settings fields: 8 doubles up
  // to density_scaling, 7 flags, 2 doubles, the check interval) is refused
  // before allocating, not with std::bad_alloc.
  std::string corrupt = text;
  const std::uint64_t huge = std::uint64_t{1} << 40;
  const std::size_t settings_bytes = 8 * sizeof(double) + 7 * sizeof(bool) + 2 * sizeof(double) + sizeof(std::uint32_t);
  std::memcpy(corrupt.data() + 8 + settings_bytes, &huge, sizeof huge);
  std::stringstream bad_length(corrupt);
  try {
    Model::load(bad_length);
    FAIL() << "a corrupt length was accepted";
  } catch (const std::bad_alloc&) {
    FAIL() << "a corrupt length reached the allocator";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("corrupt"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace demfdm::dem
