#pragma once

namespace demfdm::dem {

// Inertial number of a sheared granular assembly (GDR MiDi 2004, Eur. Phys. J. E 14: 341-365; da Cruz et al.
// 2005, Phys. Rev. E 72: 021309):
//     I = gamma_dot d sqrt(rho_s / p),
// the ratio of the time a grain takes to rearrange under the confining pressure p, d sqrt(rho_s / p), to the
// time of the imposed deformation, 1 / gamma_dot. Below I ~ 1e-3 the stresses no longer depend on the rate
// (quasi-static regime), which is what a strain-controlled "slow enough" loading must achieve; above ~ 1e-1
// the assembly flows like a dense fluid. Returns 0 when p <= 0 (no confinement: no rate effect measurable)
// and throws std::invalid_argument for a non-finite rate or a negative diameter or density.
double inertial_number(double strain_rate, double diameter, double grain_density, double pressure);

// The limit below which the coupled run calls its loading quasi-static.
inline constexpr double kQuasiStaticInertialNumber = 1.0e-3;
// Below this plate pressure (Pa) the column is seating, not confined (the weight of ~40 mm of gravel,
// rho_s g h = 2650 x 9.81 x 0.04): I -> infinity as p -> 0 there says nothing about the rate, so the check
// starts above it.
inline constexpr double kSeatingPressure = 1.0e3;

}  // namespace demfdm::dem
