#pragma once
#include <cmath>

#include "demfdm/dem/contact_parameters.hpp"

// The linear contact law (PFC2D linear model with the rrlinear rolling resistance) as stateless pieces over
// scalars, one per part of the law as in LAMMPS's granular sub-models (normal, damping, tangential, rolling):
// the ball–ball kernel, the ball–wall kernel and the model's energy accounting and contact report all use these,
// so the law is written once. The kernels keep the control flow (which pieces run, what accumulates where);
// each piece keeps the floating-point operation order the kernels had, so results are bitwise unchanged.
// No I/O, no allocation: everything here inlines into the kernels' loops.
namespace demfdm::dem {

// Normal: elastic spring Fn = kn * overlap (overlap > 0 in contact).
inline double normal_elastic_force(const PairParameters& pp, double overlap) { return pp.kn * overlap; }

// Damping: normal dashpot coefficient c_n = 2 beta_n sqrt(kn m*) + gamma_n m* (PFC2D critical damping ratio
// plus LAMMPS gran/hooke's mass-proportional rate). The square root is taken only when a ratio is set; where
// beta_n = 0 its term is exactly +0, so skipping it changes no bit.
inline double normal_damping_coefficient(const PairParameters& pp, double mstar) {
  double cn = pp.gamma_n * mstar;
  if (pp.beta_n != 0.0) cn += 2.0 * pp.beta_n * std::sqrt(pp.kn * mstar);
  return cn;
}

// Damping: shear dashpot coefficient c_s = 2 beta_s sqrt(ks m*) (PFC2D). It acts only while the contact sticks
// (PFC2D: no shear dashpot during slip) and only when beta_s is set.
inline bool shear_dashpot_acts(const PairParameters& pp, bool sliding) { return !sliding && pp.beta_s != 0.0; }
inline double shear_damping_coefficient(const PairParameters& pp, double mstar) {
  return 2.0 * pp.beta_s * std::sqrt(pp.ks * mstar);
}

// Energy a dashpot of coefficient c dissipates over dt at relative speed v: c v^2 dt.
inline double dashpot_dissipation(double c, double speed, double dt) { return c * speed * speed * dt; }

// Tangential and rolling: an incremental spring with a Coulomb cap (PFC2D linear model's shear force and
// rrlinear's rolling moment alike): trial = old - k * rate * dt with the relative rate at v(t - dt/2), then
// |value| <= limit; the contact slides where the trial exceeds the limit. Two pieces, so that a kernel computes
// the limit after the trial as it always did (GCC schedules the loop by source order; the other order costs
// instructions in the rolling kernel).
inline double spring_trial(double old, double stiffness, double rate, double dt) { return old - stiffness * rate * dt; }

struct CappedSpring {
  double trial = 0.0;  // the elastic update before the cap
  double value = 0.0;  // the capped value, the new history
  bool sliding = false;
};

inline CappedSpring coulomb_cap(double trial, double limit) {
  CappedSpring s;
  s.trial = trial;
  s.value = trial;
  if (std::fabs(trial) > limit) {
    s.value = std::copysign(limit, trial);
    s.sliding = true;
  }
  return s;
}

// PFC2D slip energy of a capped spring step: the mean spring value times the slip part of the displacement,
// (trial - value) / k.
inline double slip_dissipation(double old, const CappedSpring& s, double stiffness) {
  return 0.5 * (old + s.value) * (s.trial - s.value) / stiffness;
}

// Tangential: Coulomb limit |Fs| <= mu Fn on the elastic normal force.
inline double shear_limit(const PairParameters& pp, double normal_elastic) { return pp.friction * normal_elastic; }

// Rolling (PFC2D rrlinear): kr = ks Rbar^2, |Mr| <= mu_r Rbar Fn, with Rbar = ri rj / (ri + rj) between two
// balls and the ball's radius against a wall.
inline double rolling_radius(double radius_i, double radius_j, double radius_sum) {
  return radius_i * radius_j / radius_sum;
}
inline double rolling_stiffness(const PairParameters& pp, double rbar) { return pp.ks * rbar * rbar; }
inline double rolling_limit(const PairParameters& pp, double rbar, double normal_elastic) {
  return pp.rolling_friction * rbar * normal_elastic;
}

// Strain energy stored in a contact, added term by term to `strain` (the order of the sum is the accounting's):
// kn overlap^2 / 2 + Fs^2 / (2 ks) + Mr^2 / (2 kr), a spring of zero stiffness storing nothing.
inline void add_contact_strain_energy(double& strain, const PairParameters& pp, double overlap, double shear_force,
                                      double rbar, double rolling_moment) {
  strain += 0.5 * pp.kn * overlap * overlap;
  if (pp.ks > 0.0) strain += shear_force * shear_force / (2.0 * pp.ks);
  const double kr = rolling_stiffness(pp, rbar);
  if (kr > 0.0) strain += rolling_moment * rolling_moment / (2.0 * kr);
}

}  // namespace demfdm::dem
