#pragma once

namespace demfdm {

// Lame constants from Young's modulus and Poisson's ratio: lambda = E nu / ((1 + nu)(1 - 2 nu)),
// G = E / (2 (1 + nu)). Throw std::invalid_argument unless E > 0 and -1 < nu < 0.5.
double lame_lambda(double youngs_modulus, double poisson_ratio);
double lame_shear_modulus(double youngs_modulus, double poisson_ratio);

}  // namespace demfdm
