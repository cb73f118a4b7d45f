#include "demfdm/dem/critical_timestep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace demfdm::dem {

double critical_timestep(const BallState& balls, const NeighbourList& list, const PairParameterTable& table,
                         const WallSystem& walls, const std::vector<PairParameters>& wall_parameters,
                         bool rotation) {
  const std::size_t n = balls.size();
  std::vector<double> k_trans(n, 0.0), k_shear(n, 0.0);
  for (std::size_t p = 0; p < list.first.size(); ++p) {
    const std::uint32_t i = list.first[p], j = list.second[p];
    const PairParameters& pp = table.at(balls.material[i], balls.material[j]);
    k_trans[i] += pp.kn + pp.ks;
    k_trans[j] += pp.kn + pp.ks;
    k_shear[i] += pp.ks;
    k_shear[j] += pp.ks;
  }
  for (std::size_t c = 0; c < list.wall_ball.size(); ++c) {
    const PairParameters& pp = wall_parameters[walls.material[list.wall_segment[c]]];
    k_trans[list.wall_ball[c]] += pp.kn + pp.ks;
    k_shear[list.wall_ball[c]] += pp.ks;
  }
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    double kt = k_trans[i], ks = k_shear[i];
    if (kt <= 0.0) {
      const PairParameters& pp = table.at(balls.material[i], balls.material[i]);
      kt = pp.kn + pp.ks;
      ks = pp.ks;
    }
    // The inertial mass and inertia (density scaling f: the step grows by sqrt(f)).
    if (kt > 0.0) dt = std::min(dt, std::sqrt(1.0 / (balls.inv_inertial_mass[i] * kt)));
    if (rotation && ks > 0.0) {
      const double inertia = 1.0 / balls.inv_inertia[i];
      dt = std::min(dt, std::sqrt(inertia / (ks * balls.radius[i] * balls.radius[i])));
    }
  }
  return dt;
}

}  // namespace demfdm::dem
