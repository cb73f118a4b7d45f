#include "demfdm/dem/contact_parameters.hpp"

#include <algorithm>

namespace demfdm::dem {

namespace {
// Springs in series (PFC2D linear model with ball stiffnesses): k = k1 k2 / (k1 + k2).
double in_series(double k1, double k2) { return (k1 + k2 > 0.0) ? k1 * k2 / (k1 + k2) : 0.0; }
}  // namespace

PairParameterTable make_pair_table(const std::vector<BallMaterial>& materials) {
  PairParameterTable table;
  table.material_count = materials.size();
  table.entries.resize(materials.size() * materials.size());
  for (std::size_t a = 0; a < materials.size(); ++a) {
    for (std::size_t b = 0; b < materials.size(); ++b) {
      const BallMaterial& A = materials[a];
      const BallMaterial& B = materials[b];
      PairParameters& p = table.entries[a * materials.size() + b];
      p.kn = in_series(A.kn, B.kn);
      p.ks = in_series(A.ks, B.ks);
      p.friction = std::min(A.friction, B.friction);
      p.beta_n = 0.5 * (A.damping_ratio_normal + B.damping_ratio_normal);
      p.beta_s = 0.5 * (A.damping_ratio_shear + B.damping_ratio_shear);
      p.gamma_n = 0.5 * (A.damping_rate_normal + B.damping_rate_normal);
      p.rolling_friction = std::min(A.rolling_friction, B.rolling_friction);
    }
  }
  return table;
}

PairParameters wall_pair_parameters(const WallMaterial& wall) {
  PairParameters p;
  p.kn = wall.kn;
  p.ks = wall.ks;
  p.friction = wall.friction;
  p.beta_n = wall.damping_ratio_normal;
  p.beta_s = wall.damping_ratio_shear;
  p.gamma_n = wall.damping_rate_normal;
  p.rolling_friction = wall.rolling_friction;
  return p;
}

}  // namespace demfdm::dem
