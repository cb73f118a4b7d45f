#pragma once

namespace demfdm {

// Hughes & Withers (1974), "Reinforcing of soft cohesive soils with stone columns", Ground Engineering 7(3),
// 42-49: the limit vertical stress of a single column bulging into clay. The clay around the bulge is an
// expanding cylindrical cavity (AXISYMMETRIC cavity expansion, after Gibson & Anderson's pressuremeter limit
// pressure, simplified to sigma'_r,lim = sigma'_r0 + 4 c_u), and the column at its limit is in a passive
// Rankine state under that confinement:
//     sigma'_v,lim = K_p (sigma'_r0 + 4 c_u),   K_p = (1 + sin phi_c) / (1 - sin phi_c).
// sigma'_r0 is the clay's initial lateral effective stress at the bulging depth, c_u its undrained strength.
// A plane-strain cell bulges as a strip, not as a cylinder (its cavity limit is lower): a band to compare with,
// not what the plane-strain cell must reach (project VERIFICATION.md, "Axisymmetric references").
struct HughesWithersLimit {
  double passive_earth_pressure_coefficient = 0.0;  // K_p
  double limit_radial_stress = 0.0;                 // sigma'_r0 + 4 c_u (Pa)
  double limit_vertical_stress = 0.0;               // sigma'_v,lim (Pa)
};

// Throws std::invalid_argument unless 0 < friction_angle_deg < 90 (degrees), lateral_effective_stress >= 0 and
// undrained_strength >= 0 (Pa), all finite.
HughesWithersLimit hughes_withers_limit(double friction_angle_deg, double lateral_effective_stress,
                                        double undrained_strength);

}  // namespace demfdm
