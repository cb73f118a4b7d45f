#include "demfdm/fdm/mohr_coulomb_model.hpp"

#include <utility>

namespace demfdm::fdm {

std::uint8_t mohr_coulomb_return(double& sxx, double& syy, double& szz, double& sxy, const MohrCoulombConstants& k) {
  const double center = 0.5 * (sxx + syy);
  const double half_diff = 0.5 * (sxx - syy);
  const double radius = std::sqrt(half_diff * half_diff + sxy * sxy);
  // Principal direction in the plane is kept: the correction is coaxial (isotropic elasticity). Mohr's circle
  // rather than an Eigen eigen-decomposition, which costs about twice the instructions per return and rounds
  // differently (README, "Where Eigen is used and where not").
  double cos2 = 1.0;
  double sin2 = 0.0;
  if (radius > 0.0) {
    cos2 = half_diff / radius;
    sin2 = sxy / radius;
  }
  double principal[3] = {center - radius, center + radius, szz};  // in-plane minor, in-plane major, zz
  int order[3] = {0, 1, 2};                                       // principal[order[0]] <= ... <= [order[2]]
  if (principal[order[0]] > principal[order[1]]) std::swap(order[0], order[1]);
  if (principal[order[1]] > principal[order[2]]) std::swap(order[1], order[2]);
  if (principal[order[0]] > principal[order[1]]) std::swap(order[0], order[1]);
  double s1 = principal[order[0]];
  double s2 = principal[order[1]];
  double s3 = principal[order[2]];

  const double fs = s1 - s3 * k.n_phi + k.cohesion_term;
  const double ft = k.tension_limit - s3;
  // h = 0 bisects the two surfaces near their intersection and decides which one the stress returns to.
  const double h = s3 - k.tension_limit + k.alpha_p * (s1 - k.sigma_p);
  std::uint8_t mode = 0;
  if (ft < 0.0 && h > 0.0) {
    // Tension: sigma3 returns to sigma_t; flow rule g = -sigma3 (FLAC).
    const double lambda_t = ft / k.alpha1;
    s1 += lambda_t * k.alpha2;
    s2 += lambda_t * k.alpha2;
    s3 += lambda_t * k.alpha1;
    mode = plastic_state::tension_now;
  } else if (fs < 0.0) {
    // Shear: flow rule g = sigma1 - sigma3 N_psi.
    const double lambda_s = fs / k.shear_lambda_denominator;
    s1 -= lambda_s * (k.alpha1 - k.alpha2 * k.n_psi);
    s2 -= lambda_s * k.alpha2 * (1.0 - k.n_psi);
    s3 -= lambda_s * (k.alpha2 - k.alpha1 * k.n_psi);
    mode = plastic_state::shear_now;
  } else {
    return 0;
  }
  principal[order[0]] = s1;
  principal[order[1]] = s2;
  principal[order[2]] = s3;
  const double new_center = 0.5 * (principal[0] + principal[1]);
  const double new_radius = 0.5 * (principal[1] - principal[0]);
  sxx = new_center + new_radius * cos2;
  syy = new_center - new_radius * cos2;
  sxy = new_radius * sin2;
  szz = principal[2];
  return mode;
}

}  // namespace demfdm::fdm
