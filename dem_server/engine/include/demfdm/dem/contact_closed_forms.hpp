#pragma once

#include <cmath>
#include <numbers>

namespace demfdm::dem {

// Closed forms of a single normal impact under the linear contact model (VERIFICATION.md, "DEM: single
// contacts"), for the tests that verify the engine and the accuracy ladder that times it. omega = sqrt(k / m*)
// with k the contact stiffness and m* the reduced mass (m for a ball on a wall, m / 2 for two equal balls).
//
// Viscous normal dashpot of critical damping ratio beta: a damped half oscillation,
//     t_c = pi / (omega sqrt(1 - beta^2)),   e = exp(-beta pi / sqrt(1 - beta^2)).
// PFC local damping alpha (the force reduced by alpha while the ball speeds up, raised while it slows down):
// a quarter period at stiffness k (1 + alpha) going in and one at k (1 - alpha) coming out,
//     t_c = pi / (2 omega) (1 / sqrt(1 + alpha) + 1 / sqrt(1 - alpha)),   e = sqrt((1 - alpha) / (1 + alpha)).
// With both zero: t_c = pi / omega, e = 1. The two dissipations are not combined (alpha > 0 takes precedence).
inline double impact_contact_duration(double omega, double beta, double alpha) {
  constexpr double pi = std::numbers::pi;
  if (alpha > 0.0) return pi / (2.0 * omega) * (1.0 / std::sqrt(1.0 + alpha) + 1.0 / std::sqrt(1.0 - alpha));
  return pi / (omega * std::sqrt(1.0 - beta * beta));
}

inline double impact_restitution(double beta, double alpha) {
  constexpr double pi = std::numbers::pi;
  if (alpha > 0.0) return std::sqrt((1.0 - alpha) / (1.0 + alpha));
  return std::exp(-beta * pi / std::sqrt(1.0 - beta * beta));
}

}  // namespace demfdm::dem
