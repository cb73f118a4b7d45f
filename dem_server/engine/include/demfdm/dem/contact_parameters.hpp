#pragma once
#include <cstddef>
#include <vector>

namespace demfdm::dem {

// Properties of a ball material. The contact between balls A and B uses stiffnesses in series,
// k = kA kB / (kA + kB) (PFC2D linear model with ball stiffnesses), the smaller friction coefficient and the
// mean damping ratios.
struct BallMaterial {
  double density = 2650.0;      // kg/m^3
  double kn = 1e8;              // ball normal stiffness (N/m)
  double ks = 1e8;              // ball shear stiffness (N/m)
  double friction = 0.5;        // Coulomb coefficient mu
  double damping_ratio_normal = 0.0;  // critical damping ratio beta_n: c_n = 2 beta_n sqrt(k_n m*)
  double damping_ratio_shear = 0.0;   // critical damping ratio beta_s: c_s = 2 beta_s sqrt(k_s m*)
  double damping_rate_normal = 0.0;   // gamma_n (1/s): c_n += gamma_n m* (LAMMPS gran/hooke form)
  double rolling_friction = 0.0;      // mu_r of the rolling resistance (0: off)
};

// Properties of a ball–wall contact (the wall's material gives the contact stiffness directly, m* = m_ball).
struct WallMaterial {
  double kn = 1e8;
  double ks = 1e8;
  double friction = 0.5;
  double damping_ratio_normal = 0.0;
  double damping_ratio_shear = 0.0;
  double damping_rate_normal = 0.0;
  double rolling_friction = 0.0;
};

// Contact law constants of one material pair, precomputed so the force kernel does no per-contact division
// beyond what geometry needs.
struct PairParameters {
  double kn = 0.0, ks = 0.0, friction = 0.0;
  double beta_n = 0.0, beta_s = 0.0, gamma_n = 0.0;
  double rolling_friction = 0.0;
};

// Ball–ball pair table over material indices (row-major, n x n).
struct PairParameterTable {
  std::size_t material_count = 0;
  std::vector<PairParameters> entries;
  const PairParameters& at(std::size_t a, std::size_t b) const { return entries[a * material_count + b]; }
};

PairParameterTable make_pair_table(const std::vector<BallMaterial>& materials);
PairParameters wall_pair_parameters(const WallMaterial& wall);

}  // namespace demfdm::dem
