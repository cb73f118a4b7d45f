// Density scaling (ModelSettings::density_scaling = f): the inertial mass and inertia are f times the true ones,
// the weight is not. What it must preserve (static states, slow loading) and what it must not (free fall).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "demfdm/dem/biaxial_test.hpp"
#include "demfdm/dem/model.hpp"
#include "test_assemblies.hpp"

namespace demfdm::dem {
namespace {

constexpr double kGravity = 9.81;

ModelSettings scaled(double f, double gravity_y = 0.0) {
  ModelSettings s;
  s.density_scaling = f;
  s.gravity_y = gravity_y;
  return s;
}

// One ball dropped onto a floor from just above it, settled by local damping: the floor carries its weight.
struct Resting {
  double floor_force = 0.0, mass = 0.0, overlap = 0.0;
};

Resting rest_on_floor(double f) {
  const WallMaterial floor = testing::steel(0.0);
  Model m(scaled(f, -kGravity), {testing::gravel(0.5)}, {floor});
  const std::size_t g = m.add_wall("floor", {-0.05, 0.05}, {0.0, 0.0}, {{0u, 1u}});
  constexpr double r = 0.005;
  m.add_ball(0.0, r, r);
  m.run(3000);
  Resting out;
  out.floor_force = m.walls().groups[g].force_y;
  out.mass = m.balls().mass[0];
  out.overlap = r - m.balls().y[0];
  return out;
}

// (a) The weight is the true mass's: the static contact force is m g whatever f is, and so is the overlap.
TEST(DensityScaling, StaticContactForceIsTheTrueWeight) {
  const Resting plain = rest_on_floor(1.0), heavy = rest_on_floor(100.0);
  const double weight = plain.mass * kGravity;
  EXPECT_EQ(heavy.mass, plain.mass);  // the reported mass is the true one
  EXPECT_NEAR(-plain.floor_force, weight, 1e-9 * weight);
  EXPECT_NEAR(-heavy.floor_force, weight, 1e-9 * weight);
  EXPECT_NEAR(heavy.overlap, weight / testing::steel().kn, 1e-9 * plain.overlap);
}

// (b) The critical step of the same assembly grows by sqrt(f), to round-off, translation and rotation alike.
TEST(DensityScaling, CriticalStepGrowsBySqrtF) {
  Model source(ModelSettings{}, {testing::gravel(0.5)}, {testing::steel(0.3)});
  testing::add_box(source, 0.1);
  testing::add_packing(source, 0.1, 4, 0.2);
  const double reference = source.critical_timestep();
  for (const double f : {4.0, 100.0, 1e4}) {
    Model copy(scaled(f), {testing::gravel(0.5)}, {testing::steel(0.3)});
    testing::add_box(copy, 0.1);
    const BallState& b = source.balls();
    for (std::size_t i = 0; i < b.size(); ++i) copy.add_ball(b.x[i], b.y[i], b.radius[i]);
    copy.settings().skin = source.neighbours().skin;  // the same candidate contacts
    EXPECT_NEAR(copy.critical_timestep() / reference, std::sqrt(f), 1e-13 * std::sqrt(f)) << "f = " << f;
  }
}

// The deviator q = sigma_a - sigma_l of a biaxial history at axial strain eps (linear between points).
double deviator_at(const BiaxialResult& r, double eps) {
  const auto& h = r.history;
  for (std::size_t k = 1; k < h.size(); ++k) {
    if (h[k].axial_strain >= eps) {
      const double t = (eps - h[k - 1].axial_strain) / (h[k].axial_strain - h[k - 1].axial_strain);
      const double q0 = h[k - 1].sigma_axial - h[k - 1].sigma_lateral, q1 = h[k].sigma_axial - h[k].sigma_lateral;
      return q0 + t * (q1 - q0);
    }
  }
  ADD_FAILURE() << "the history ends before axial strain " << eps;
  return 0.0;
}

// A biaxial sample generated and consolidated with its true inertia (f = 1), kept as a checkpoint, so that the
// shear runs differ by f alone.
struct PreparedBiaxial {
  std::string checkpoint;
  BiaxialWalls walls;
  BiaxialTest spec;
};

PreparedBiaxial prepare_biaxial() {
  BallMaterial ball = testing::gravel(0.5);
  ball.kn = 1e8;
  ball.ks = 5e7;
  WallMaterial wall = testing::steel(0.0);
  wall.kn = 1e8;
  wall.ks = 5e7;
  Model m(ModelSettings{}, {ball}, {wall});
  PreparedBiaxial out;
  out.spec.width = 0.08;
  out.spec.height = 0.16;
  out.spec.gradation.min_radius = 0.003;
  out.spec.gradation.max_radius = 0.005;
  out.spec.max_axial_strain = 0.01;
  RandomStream random(7);
  out.walls = prepare_biaxial_sample(m, out.spec, random);
  std::stringstream file;
  m.save(file);
  out.checkpoint = file.str();
  return out;
}

BiaxialResult shear(const PreparedBiaxial& sample, double f, double strain_rate) {
  std::stringstream file(sample.checkpoint);
  Model m = Model::load(file);
  m.set_density_scaling(f);
  BiaxialTest spec = sample.spec;
  spec.axial_strain_rate = strain_rate;
  return shear_biaxial_sample(m, sample.walls, spec);
}

// Largest |q_f - q_1| up to 1 % axial strain (the branch up to the peak, which is deterministic: past the peak,
// packings that differ at round-off part by ~5 %), relative to the largest q_1 there.
double deviator_change(const BiaxialResult& reference, const BiaxialResult& scaled_run) {
  double worst = 0.0, peak = 0.0;
  for (const double eps : {0.00125, 0.0025, 0.00375, 0.005, 0.00625, 0.0075, 0.00875, 0.0099}) {
    const double q1 = deviator_at(reference, eps);
    worst = std::max(worst, std::fabs(deviator_at(scaled_run, eps) - q1));
    peak = std::max(peak, q1);
  }
  return worst / peak;
}

// (c) Quasi-static loading is what density scaling preserves: a biaxial test (208 disks, 100 kPa) sheared slowly,
// eps_dot = 0.005 /s, so that the inertial number with the scaled density I = eps_dot d sqrt(f rho / p) is 6.5e-5
// at f = 100, gives the same deviator at each strain up to 1 % with f = 1 and f = 100, to within 3 % of the
// largest (measured 1.5 %). It can fail: at f = 1e4 (I = 6.5e-4) the deviator rises by ~10 %. With the automatic
// step the scaled run is, cycle for cycle, the unscaled one loaded sqrt(f) times faster, so this is the rate
// sensitivity of the sample: measured 3 % at 1.25 % strain with f = 100, 17 % at 2 % with f = 100 at 0.02 /s.
TEST(DensityScaling, SlowBiaxialDeviatorDoesNotMove) {
  constexpr double kRate = 0.005;  // 1/s
  const PreparedBiaxial sample = prepare_biaxial();
  const BiaxialResult plain = shear(sample, 1.0, kRate);
  const double slow = deviator_change(plain, shear(sample, 100.0, kRate));
  const double fast = deviator_change(plain, shear(sample, 1e4, kRate));
  std::printf("biaxial, %zu disks, eps_dot %.3g /s: deviator change against f = 1 up to 1 %% strain: %.3g of the "
              "largest at f = 100, %.3g at f = 1e4\n", plain.ball_count, kRate, slow, fast);
  EXPECT_LT(slow, 0.03);
  EXPECT_GT(fast, 0.03);
}

// (d) Dynamics are NOT preserved: a ball in free fall accelerates at g / f (its weight m g acts on the inertial
// mass f m). The leapfrog is exact for constant acceleration a: after n steps from rest the drop is
// a dt^2 n (n + 1) / 2. A scene whose answer depends on inertia must not use density scaling.
TEST(DensityScaling, FreeFallIsSlowedByF) {
  for (const double f : {1.0, 100.0}) {
    ModelSettings s = scaled(f, -kGravity);
    s.timestep = 1e-4;
    s.local_damping = 0.0;  // damping would take alpha |F| off the weight
    Model m(s, {testing::gravel(0.5)}, {});
    m.add_ball(0.0, 0.0, 0.005);
    constexpr int kSteps = 1000;
    m.run(kSteps);
    const double dt = s.timestep;
    const double expected = kGravity / f * dt * dt * kSteps * (kSteps + 1) / 2.0;
    EXPECT_NEAR(-m.balls().y[0], expected, 1e-12 * expected) << "f = " << f;
  }
}

}  // namespace
}  // namespace demfdm::dem
