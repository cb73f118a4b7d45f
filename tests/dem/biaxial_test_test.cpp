// Servo-controlled biaxial test on a few hundred disks: the confining stress is held, and the peak friction
// angle and the dilatancy rise with the contact friction coefficient.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "demfdm/dem/biaxial_test.hpp"

namespace demfdm::dem {
namespace {

BiaxialResult run_biaxial(double mu, std::uint64_t seed) {
  ModelSettings s;
  BallMaterial ball;
  ball.density = 2650.0;
  ball.kn = 1e8;
  ball.ks = 5e7;
  ball.friction = mu;
  WallMaterial wall;
  wall.kn = 1e8;
  wall.ks = 5e7;
  wall.friction = 0.0;
  Model m(s, {ball}, {wall});
  BiaxialTest spec;
  spec.width = 0.1;
  spec.height = 0.2;
  spec.gradation.min_radius = 0.003;
  spec.gradation.max_radius = 0.005;
  spec.max_axial_strain = 0.04;
  spec.axial_strain_rate = 0.1;  // slow enough for the servo: its lag is v / G
  RandomStream random(seed);
  const BiaxialWalls walls = prepare_biaxial_sample(m, spec, random);
  BiaxialResult r = shear_biaxial_sample(m, walls, spec);
  double worst_confinement = 0.0, mean_confinement = 0.0;
  for (const BiaxialPoint& p : r.history) {
    const double error = p.sigma_lateral / spec.confining_stress - 1.0;
    worst_confinement = std::max(worst_confinement, std::fabs(error));
    mean_confinement += error / static_cast<double>(r.history.size());
  }
  std::printf("biaxial mu %.2f: %zu balls, porosity %.3f, peak friction angle %.2f deg at eps_a %.4f, dilatancy "
              "%.2f deg, confining error mean %.4f worst %.3f\n", mu, r.ball_count, r.initial_porosity,
              r.peak_friction_angle_deg, r.axial_strain_at_peak, r.dilatancy_angle_deg, mean_confinement,
              worst_confinement);
  // The servo holds the confining stress up to its lag: a wall moving at v needs an error v / G
  // (G = alpha A / (kn N dt)), about 1 % at this strain rate (it grows with the rate).
  EXPECT_LT(std::fabs(mean_confinement), 0.025);
  EXPECT_LT(worst_confinement, 0.05);
  return r;
}

TEST(BiaxialTest, FrictionAngleRisesWithContactFriction) {
  const BiaxialResult low = run_biaxial(0.1, 1);
  const BiaxialResult high = run_biaxial(0.5, 1);
  EXPECT_GT(high.peak_friction_angle_deg, low.peak_friction_angle_deg + 5.0);
  // Plausibility for disk assemblies without rolling resistance.
  EXPECT_GT(low.peak_friction_angle_deg, 5.0);
  EXPECT_LT(high.peak_friction_angle_deg, 40.0);
  EXPECT_GT(high.dilatancy_angle_deg, low.dilatancy_angle_deg);
}

}  // namespace
}  // namespace demfdm::dem
