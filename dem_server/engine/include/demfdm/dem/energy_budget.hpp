#pragma once

namespace demfdm::dem {

// Cumulative energy terms (J). Kinetic and strain energy are states and are evaluated on demand; the others are
// accumulated each cycle only when energy tracking is on. Balance (checked by a test):
//   kinetic + strain + friction + viscous + local_damping = initial (kinetic + strain) + wall_work + body_work
struct EnergyBudget {
  double friction = 0.0;       // Coulomb slip (shear and rolling), >= 0
  double viscous = 0.0;        // viscous contact dashpots, >= 0
  double local_damping = 0.0;  // PFC local non-viscous damping, >= 0
  double wall_work = 0.0;      // work done by moving walls on the balls
  double body_work = 0.0;      // work done by gravity
};

struct EnergyState {
  double kinetic = 0.0;  // translational + rotational, from the current (half-step) velocities
  double strain = 0.0;   // Fn^2/(2 kn) + Fs^2/(2 ks) + Mr^2/(2 kr) over all contacts
};

}  // namespace demfdm::dem
