#pragma once

namespace demfdm {

// Undrained strength in triaxial compression of a Modified Cam Clay from its state (p'0, p'c), after Wood (1990),
// "Soil Behaviour and Critical State Soil Mechanics", sec. 6.4 and 10.3 (also Potts & Zdravkovic 1999, sec. 7.9).
// The specific volume of a state depends on p' and p'c alone, v = N - lambda ln p'c + kappa ln(p'c / p') (the
// isotropic NCL v = N - lambda ln p' through p'c, then the swelling line; independent of q, so it holds for an
// anisotropic K0 start inside the yield surface). Undrained, v stays v0, and the path ends on the critical
// state line v = Gamma - lambda ln p'_f with N - Gamma = (lambda - kappa) ln 2 (the MCC ellipse's top at p'c / 2).
// Equating:
//     p'_f = p'0 (p'c / (2 p'0))^Lambda,   Lambda = (lambda - kappa) / lambda,
//     q_f = M p'_f,   c_u = q_f / 2.
// (c_u / p'0 = (M / 2) (R_p / 2)^Lambda with R_p = p'c / p'0, Wood's form.) Triaxial compression: a plane-strain
// undrained path ends at another p'_f and q_f in a model whose M is the triaxial one; quoted as the clay's c_u.
struct CamClayUndrainedStrength {
  double plastic_volumetric_ratio = 0.0;  // Lambda = (lambda - kappa) / lambda
  double failure_mean_stress = 0.0;       // p'_f (Pa)
  double undrained_strength = 0.0;        // c_u = M p'_f / 2 (Pa)
};

// Throws std::invalid_argument unless 0 < kappa < lambda, M > 0, p'0 > 0 and p'c >= p'0 (the state inside or on
// the yield surface through it), all finite.
CamClayUndrainedStrength cam_clay_undrained_strength(double lambda, double kappa, double critical_state_ratio,
                                                     double mean_effective_stress, double preconsolidation_stress);

}  // namespace demfdm
