#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace demfdm::dem {

// Disks in structure-of-arrays form. The array index of a ball changes when the neighbour search sorts balls
// spatially; `id` is the permanent identity that output and the coupling refer to.
struct BallState {
  std::vector<std::uint32_t> id;
  std::vector<double> x, y;          // centre (m)
  std::vector<double> vx, vy;        // translational velocity (m/s); between cycles it is v(t - dt/2)
  std::vector<double> omega;         // angular velocity (rad/s), counter-clockwise positive
  std::vector<double> radius;        // (m)
  // Density scaling (ModelSettings::density_scaling, f >= 1): the grain's weight and every physical report use the
  // true mass; the law of motion, the critical step and the contact dashpots use the inertial mass f m and the
  // inertial moment f m r^2 / 2. With f = 1 the two are the same.
  std::vector<double> mass;               // true mass rho pi r^2 t (kg): weight m g, reported masses
  std::vector<double> inv_inertial_mass;  // 1 / (f m)
  std::vector<double> inv_inertia;        // 1 / (f m r^2 / 2), solid disk
  std::vector<double> fx, fy;        // contact force sum of the current cycle (N)
  std::vector<double> moment;        // contact moment sum of the current cycle (N m)
  std::vector<std::uint8_t> material;  // index into the ball material table

  std::size_t size() const { return x.size(); }
};

// Appends one disk of density rho and out-of-plane thickness t at rest, its inertia scaled by density_scaling;
// returns its array index.
std::size_t append_ball(BallState& balls, std::uint32_t id, double x, double y, double radius, double density,
                        double thickness, double density_scaling, std::uint8_t material);

// Gives ball i the radius r and the true mass, inverse inertial mass and inverse inertia of a solid disk of that
// radius (radius expansion, generation).
void set_ball_radius(BallState& balls, std::size_t i, double radius, double density, double thickness,
                     double density_scaling);

// Reorders every per-ball array so that new index k holds old ball order[k] (a shorter order drops balls).
void permute_balls(BallState& balls, const std::vector<std::uint32_t>& order);

}  // namespace demfdm::dem
