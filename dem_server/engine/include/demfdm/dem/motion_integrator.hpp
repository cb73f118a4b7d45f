#pragma once

#include "demfdm/dem/ball_state.hpp"
#include "demfdm/dem/neighbour_list.hpp"

namespace demfdm::dem {

struct MotionResult {
  double max_displacement_squared = 0.0;  // since the last neighbour-list build
  double local_damping_dissipation = 0.0; // this cycle (J), energy tracking only
  double body_work = 0.0;
  bool finite = true;                     // every new position and velocity is finite
};

// Central-difference law of motion (PFC): per degree of freedom F = F_contact + m g,
// F_d = -alpha |F| sign(v) (local non-viscous damping, v = v(t - dt/2)),
// v(t + dt/2) = v(t - dt/2) + (F + F_d) / (f m) dt, x(t + dt) = x(t) + v(t + dt/2) dt,
// with m the true mass (the weight m g) and f m the inertial mass of density scaling f (balls.inv_inertial_mass
// carries it; `density_scaling` is the same f, for the weight's acceleration g / f). Clears the force sums for the
// next cycle. Work terms use the mean of old and new velocity, which makes the change of the inertial kinetic
// energy equal to the work exactly.
void integrate_motion(BallState& balls, double gravity_x, double gravity_y, double density_scaling, double alpha,
                      double dt, bool rotation, bool track_energy, const NeighbourList& list, MotionResult& result);

}  // namespace demfdm::dem
