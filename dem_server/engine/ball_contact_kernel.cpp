#include "demfdm/dem/ball_contact_kernel.hpp"

#include <algorithm>
#include <cmath>

#include "demfdm/dem/contact_law.hpp"

namespace demfdm::dem {

namespace {

// Linear contact law over all neighbour pairs, one instantiation per feature set (contact_features.hpp).
struct BallContactKernel {
  template <ContactFeatures F>
  static void run(BallState& balls, const NeighbourList& list, BallPairHistory& history,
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
    const double* inv_mass = balls.inv_inertial_mass.data();  // the dashpots' m*: inertial (see below)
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
        if constexpr (F.shear) shear_force[p] = 0.0;
        if constexpr (F.rolling) rolling_moment[p] = 0.0;
        continue;
      }
      ++contacts;
      const PairParameters& pp = uniform ? params[0] : params[material[i] * material_count + material[j]];
      const double d = std::sqrt(d2);
      double inv_d, mstar = 0.0;
      if constexpr (F.viscous) {
        // One division for both 1/d and m* = 1 / (1/m_i + 1/m_j): q = 1 / (d (1/m_i + 1/m_j)). m is the inertial
        // mass: a damping ratio is relative to the critical damping of the contact oscillation, which density
        // scaling slows (c = 2 beta sqrt(k m*) keeps beta the ratio it is set to).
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
      const double fn_elastic = normal_elastic_force(pp, overlap);
      const double dvx = vx[j] - vx[i], dvy = vy[j] - vy[i];
      double fn = fn_elastic;
      if constexpr (F.viscous) {
        const double vn = dvx * nx + dvy * ny;
        const double cn = normal_damping_coefficient(pp, mstar);
        fn -= cn * vn;
        if constexpr (F.energy) viscous_loss += dashpot_dissipation(cn, vn, dt);
      }
      double force_x = fn * nx, force_y = fn * ny;  // on j
      if constexpr (F.shear) {
        double vt = -dvx * ny + dvy * nx;  // along t = (-ny, nx)
        double ci = 0.0, cj = 0.0;
        if constexpr (F.rotation) {
          ci = radius[i] - 0.5 * overlap;  // centre-to-contact-point distances
          cj = radius[j] - 0.5 * overlap;
          vt -= omega[i] * ci + omega[j] * cj;
        }
        const double fs_old = shear_force[p];
        const double trial = spring_trial(fs_old, pp.ks, vt, dt);
        const CappedSpring fs = coulomb_cap(trial, shear_limit(pp, fn_elastic));
        if constexpr (F.energy) {
          if (fs.sliding) friction_loss += slip_dissipation(fs_old, fs, pp.ks);
        }
        shear_force[p] = fs.value;
        double ft = fs.value;
        if constexpr (F.viscous) {
          if (shear_dashpot_acts(pp, fs.sliding)) {
            const double cs = shear_damping_coefficient(pp, mstar);
            ft -= cs * vt;
            if constexpr (F.energy) viscous_loss += dashpot_dissipation(cs, vt, dt);
          }
        }
        force_x -= ft * ny;
        force_y += ft * nx;
        if constexpr (F.rotation) {
          moment[i] -= ci * ft;
          moment[j] -= cj * ft;
        }
      }
      if constexpr (F.rolling) {
        const double rbar = rolling_radius(radius[i], radius[j], rsum);
        const double kr = rolling_stiffness(pp, rbar);
        const double mr_old = rolling_moment[p];
        const double trial = spring_trial(mr_old, kr, omega[j] - omega[i], dt);
        const CappedSpring mr = coulomb_cap(trial, rolling_limit(pp, rbar, fn_elastic));
        if constexpr (F.energy) {
          if (mr.sliding && kr > 0.0) friction_loss += slip_dissipation(mr_old, mr, kr);
        }
        rolling_moment[p] = mr.value;
        moment[j] += mr.value;
        moment[i] -= mr.value;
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
};

}  // namespace

void ball_contact_forces(BallState& balls, const NeighbourList& list, BallPairHistory& history,
                         const PairParameterTable& table, double dt, const ContactFeatures& features,
                         ContactPassResult& result) {
  kContactKernels<BallContactKernel>[contact_feature_index(features)](balls, list, history, table, dt, result);
}

}  // namespace demfdm::dem
