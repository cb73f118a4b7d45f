#include "demfdm/dem/ball_contact_kernel.hpp"

#include <algorithm>
#include <array>
#include <utility>
#include <cmath>

namespace demfdm::dem {

namespace {

template <bool Rotation, bool Shear, bool Rolling, bool Viscous, bool Energy>
void ball_contact_kernel(BallState& balls, const NeighbourList& list, BallPairHistory& history,
                         const PairParameterTable& table, double dt, ContactPassResult& result) {
  const std::size_t pair_count = list.first.size();
  const std::uint32_t* first = list.first.data();
  const std::uint32_t* second = list.second.data();
  const double* x = balls.x.data();
  const double* y = balls.y.data();
  const double* vx = balls.vx.data();
  const double* vy = balls.vy.data();
  const double* omega = balls.omega.data();
  const double* radius = balls.radius.data();
  const double* inv_mass = balls.inv_mass.data();
  const std::uint8_t* material = balls.material.data();
  double* fx = balls.fx.data();
  double* fy = balls.fy.data();
  double* moment = balls.moment.data();
  double* shear_force = history.shear_force.data();
  double* rolling_moment = history.rolling_moment.data();
  const PairParameters* params = table.entries.data();
  const std::size_t material_count = table.material_count;
  const bool uniform = material_count == 1;  // one material: skip the per-contact table lookup

  double worst = result.worst_overlap_ratio;
  std::uint32_t worst_first = result.worst_first, worst_second = result.worst_second;
  double friction_loss = 0.0, viscous_loss = 0.0;
  std::uint32_t contacts = 0;

  for (std::size_t p = 0; p < pair_count; ++p) {
    const std::uint32_t i = first[p], j = second[p];
    const double dx = x[j] - x[i], dy = y[j] - y[i];
    const double rsum = radius[i] + radius[j];
    const double d2 = dx * dx + dy * dy;
    if (d2 >= rsum * rsum) {
      if constexpr (Shear) shear_force[p] = 0.0;
      if constexpr (Rolling) rolling_moment[p] = 0.0;
      continue;
    }
    ++contacts;
    const PairParameters& pp = uniform ? params[0] : params[material[i] * material_count + material[j]];
    const double d = std::sqrt(d2);
    double inv_d, mstar = 0.0;
    if constexpr (Viscous) {
      // One division for both 1/d and m* = 1 / (1/m_i + 1/m_j): q = 1 / (d (1/m_i + 1/m_j)).
      const double inv_mass_sum = inv_mass[i] + inv_mass[j];
      const double q = 1.0 / (d * inv_mass_sum);
      inv_d = q * inv_mass_sum;
      mstar = q * d;
    } else {
      inv_d = 1.0 / d;
    }
    const double nx = dx * inv_d, ny = dy * inv_d;  // unit normal from i to j
    const double overlap = rsum - d;
    const double rmin = std::min(radius[i], radius[j]);
    if (overlap > worst * rmin) {
      worst = overlap / rmin;
      worst_first = i;
      worst_second = j;
    }
    const double fn_elastic = pp.kn * overlap;
    const double dvx = vx[j] - vx[i], dvy = vy[j] - vy[i];
    double fn = fn_elastic;
    if constexpr (Viscous) {
      const double vn = dvx * nx + dvy * ny;
      // c_n = 2 beta_n sqrt(kn m*) + gamma_n m*; the square root only when a damping ratio is set.
      double cn = pp.gamma_n * mstar;
      if (pp.beta_n != 0.0) cn += 2.0 * pp.beta_n * std::sqrt(pp.kn * mstar);
      fn -= cn * vn;
      if constexpr (Energy) viscous_loss += cn * vn * vn * dt;
    }
    double force_x = fn * nx, force_y = fn * ny;  // on j
    if constexpr (Shear) {
      double vt = -dvx * ny + dvy * nx;  // along t = (-ny, nx)
      double ci = 0.0, cj = 0.0;
      if constexpr (Rotation) {
        ci = radius[i] - 0.5 * overlap;  // centre-to-contact-point distances
        cj = radius[j] - 0.5 * overlap;
        vt -= omega[i] * ci + omega[j] * cj;
      }
      const double fs_old = shear_force[p];
      const double trial = fs_old - pp.ks * vt * dt;
      const double limit = pp.friction * fn_elastic;
      double fs = trial;
      bool sliding = false;
      if (std::fabs(trial) > limit) {
        fs = std::copysign(limit, trial);
        sliding = true;
        // PFC slip energy: mean shear force times the slip part of the displacement, (trial - fs) / ks.
        if constexpr (Energy) friction_loss += 0.5 * (fs_old + fs) * (trial - fs) / pp.ks;
      }
      shear_force[p] = fs;
      double ft = fs;
      if constexpr (Viscous) {
        if (!sliding && pp.beta_s != 0.0) {
          const double cs = 2.0 * pp.beta_s * std::sqrt(pp.ks * mstar);
          ft -= cs * vt;
          if constexpr (Energy) viscous_loss += cs * vt * vt * dt;
        }
      }
      force_x -= ft * ny;
      force_y += ft * nx;
      if constexpr (Rotation) {
        moment[i] -= ci * ft;
        moment[j] -= cj * ft;
      }
    }
    if constexpr (Rolling) {
      // PFC rrlinear: kr = ks Rbar^2, |Mr| <= mu_r Rbar Fn, Rbar = ri rj / (ri + rj).
      const double rbar = radius[i] * radius[j] / rsum;
      const double kr = pp.ks * rbar * rbar;
      const double mr_old = rolling_moment[p];
      const double trial = mr_old - kr * (omega[j] - omega[i]) * dt;
      const double limit = pp.rolling_friction * rbar * fn_elastic;
      double mr = trial;
      if (std::fabs(trial) > limit) {
        mr = std::copysign(limit, trial);
        if constexpr (Energy) {
          if (kr > 0.0) friction_loss += 0.5 * (mr_old + mr) * (trial - mr) / kr;
        }
      }
      rolling_moment[p] = mr;
      moment[j] += mr;
      moment[i] -= mr;
    }
    fx[j] += force_x;
    fy[j] += force_y;
    fx[i] -= force_x;
    fy[i] -= force_y;
  }
  result.worst_overlap_ratio = worst;
  result.worst_first = worst_first;
  result.worst_second = worst_second;
  result.friction_dissipation += friction_loss;
  result.viscous_dissipation += viscous_loss;
  result.contact_count += contacts;
}

using Kernel = void (*)(BallState&, const NeighbourList&, BallPairHistory&, const PairParameterTable&, double,
                        ContactPassResult&);

template <int Bits>
constexpr Kernel kernel_for() {
  return &ball_contact_kernel<(Bits & 1) != 0, (Bits & 2) != 0, (Bits & 4) != 0, (Bits & 8) != 0, (Bits & 16) != 0>;
}

template <int... Bits>
constexpr auto make_kernel_table(std::integer_sequence<int, Bits...>) {
  return std::array<Kernel, sizeof...(Bits)>{kernel_for<Bits>()...};
}

constexpr auto kKernels = make_kernel_table(std::make_integer_sequence<int, 32>{});

}  // namespace

void ball_contact_forces(BallState& balls, const NeighbourList& list, BallPairHistory& history,
                         const PairParameterTable& table, double dt, const ContactFeatures& features,
                         ContactPassResult& result) {
  // Rolling resistance acts on spins, so it needs rotation.
  const bool rolling = features.rolling && features.rotation;
  const int bits = (features.rotation ? 1 : 0) | (features.shear ? 2 : 0) | (rolling ? 4 : 0) |
                   (features.viscous ? 8 : 0) | (features.energy ? 16 : 0);
  kKernels[static_cast<std::size_t>(bits)](balls, list, history, table, dt, result);
}

}  // namespace demfdm::dem
