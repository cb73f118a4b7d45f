#pragma once

namespace demfdm {

// Priebe's (1995) basic improvement factor of a stone-column treated ground ("The design of vibro
// replacement", Ground Engineering 28(10), 31-37): an incompressible column of friction angle phi_c in an
// elastic soil with Poisson's ratio 1/3, the column's area replacement ratio a_s = A_c / A,
//     n0 = 1 + a_s [ (5 - a_s) / (4 K_ac (1 - a_s)) - 1 ],   K_ac = tan^2(45 deg - phi_c / 2),
// and the stress concentration ratio the same equilibrium implies: the footing's mean stress is
// a_s sigma_c + (1 - a_s) sigma_s, and n0 = that over sigma_s (the soil's settlement shrinks by n0 under the same
// load), so
//     m = sigma_c / sigma_s = (n0 - (1 - a_s)) / a_s = (5 - a_s) / (4 K_ac (1 - a_s)).
// A plausibility band for a granular column in clay (project VERIFICATION.md), not an exact result for it.
struct PriebeImprovement {
  double active_earth_pressure_coefficient = 0.0;  // K_ac
  double improvement_factor = 0.0;                 // n0
  double stress_concentration_ratio = 0.0;         // m = sigma_column / sigma_soil
};

// Throws std::invalid_argument unless 0 < area_ratio < 1 and 0 < friction_angle_deg < 90 (degrees).
PriebeImprovement priebe_basic_improvement(double area_ratio, double friction_angle_deg);

}  // namespace demfdm
