#include "demfdm/fdm/modified_cam_clay_model.hpp"

#include <cmath>

#include <Eigen/Core>
#include <Eigen/LU>

#include "demfdm/fdm/plastic_state.hpp"

namespace demfdm::fdm {

void cam_clay_moduli(double mean_effective_stress, double specific_volume, const CamClayProperties& properties,
                     double& bulk_modulus, double& shear_modulus) {
  const double p = mean_effective_stress > properties.minimum_mean_stress ? mean_effective_stress
                                                                          : properties.minimum_mean_stress;
  bulk_modulus = specific_volume * p / properties.kappa;
  shear_modulus = 1.5 * bulk_modulus * (1.0 - 2.0 * properties.poisson_ratio) / (1.0 + properties.poisson_ratio);
}

namespace {

// State on the return path for a given plastic multiplier: x = deps_v^p solves
// x = dgamma M^2 (2 p(x) - p_c(x)), whose left minus right side is strictly increasing in x.
struct ReturnState {
  double x = 0.0;
  double p = 0.0;
  double pc = 0.0;
};

ReturnState volumetric_state(double dgamma, double p_trial, double pc_n, double a, double c, double m2) {
  // p(x) = p_trial exp(-a x), p_c(x) = pc_n exp(c x); a = v / kappa, c = v / (lambda - kappa).
  auto residual = [&](double x, double& derivative) {
    const double p = p_trial * std::exp(-a * x);
    const double pc = pc_n * std::exp(c * x);
    derivative = 1.0 + dgamma * m2 * (2.0 * a * p + c * pc);
    return x - dgamma * m2 * (2.0 * p - pc);
  };
  double d0 = 0.0;
  const double r0 = residual(0.0, d0);
  // Bracket the root: the residual is increasing, so its sign at 0 tells the side.
  double lo = 0.0;
  double hi = 0.0;
  double step = r0 < 0.0 ? 1e-6 : -1e-6;
  double d = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double r = residual(step, d);
    if ((r0 < 0.0) == (r < 0.0)) {
      step *= 2.0;
    } else {
      break;
    }
  }
  lo = r0 < 0.0 ? 0.0 : step;
  hi = r0 < 0.0 ? step : 0.0;
  double x = 0.0;
  for (int k = 0; k < 100; ++k) {
    double deriv = 0.0;
    const double r = residual(x, deriv);
    if (r == 0.0) break;
    if (r < 0.0) {
      lo = x;
    } else {
      hi = x;
    }
    double next = x - r / deriv;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // safeguarded Newton
    if (std::abs(next - x) <= 1e-15 * (1.0 + std::abs(x))) {
      x = next;
      break;
    }
    x = next;
  }
  return {x, p_trial * std::exp(-a * x), pc_n * std::exp(c * x)};
}


// Newton iteration on the return equations r1 = x - dgamma M^2 (2 p - p_c) = 0 and
// r2 = (q^2 + M^2 p (p - p_c)) / p_c,n^2 = 0 with p = p_tr exp(-a x), p_c = p_c,n exp(c x),
// q = q_tr / (1 + 6 G dgamma). Returns false when it does not converge to an admissible root.
bool newton_return(double p_trial, double q_trial, double pc_n, double a, double c, double m2, double shear,
                   ReturnState& state, double& y_out) {
  double dgamma = 0.0;
  double x = 0.0;
  const double inv_scale = 1.0 / (pc_n * pc_n);
  for (int k = 0; k < 30; ++k) {
    const double p = p_trial * std::exp(-a * x);
    const double pc = pc_n * std::exp(c * x);
    const double denom = 1.0 + 6.0 * shear * dgamma;
    const double q = q_trial / denom;
    const double r1 = x - dgamma * m2 * (2.0 * p - pc);
    const double r2 = (q * q + m2 * p * (p - pc)) * inv_scale;
    if (std::abs(r1) <= 1e-15 * (1.0 + std::abs(x)) && std::abs(r2) <= 1e-14 * m2) {
      if (!(dgamma >= 0.0)) return false;
      state = {x, p, pc};
      y_out = 6.0 * shear * dgamma;
      return true;
    }
    Eigen::Matrix2d jacobian;  // d (r1, r2) / d (dgamma, x)
    jacobian(0, 0) = -m2 * (2.0 * p - pc);                                     // d r1 / d dgamma
    jacobian(0, 1) = 1.0 + dgamma * m2 * (2.0 * a * p + c * pc);               // d r1 / d x
    jacobian(1, 0) = -12.0 * shear * q * q / denom * inv_scale;                // d r2 / d dgamma
    jacobian(1, 1) = m2 * (-a * p * (2.0 * p - pc) - c * p * pc) * inv_scale;  // d r2 / d x
    const double det = jacobian.determinant();
    if (!(std::abs(det) > 0.0) || !std::isfinite(det)) return false;
    const Eigen::Vector2d correction = jacobian.inverse() * Eigen::Vector2d(r1, r2);
    dgamma -= correction(0);
    x -= correction(1);
    if (!std::isfinite(dgamma) || !std::isfinite(x)) return false;
  }
  return false;
}

}  // namespace

std::uint8_t cam_clay_stress_increment(double& sxx, double& syy, double& szz, double& sxy, double& preconsolidation,
                                       double& specific_volume, double dxx, double dyy, double dxy,
                                       const CamClayProperties& pr) {
  const double v = specific_volume;
  const double p_n = -(sxx + syy + szz) / 3.0;
  double bulk = 0.0;
  double shear = 0.0;
  cam_clay_moduli(p_n, v, pr, bulk, shear);
  const double volumetric = dxx + dyy;      // tension positive (deps_zz = 0)
  const double compression = -volumetric;   // deps_v, compression positive
  double p_trial = 0.0;
  if (p_n > pr.minimum_mean_stress) {
    p_trial = p_n * std::exp(v * compression / pr.kappa);
  } else {
    p_trial = p_n + bulk * compression;
  }
  const double third = volumetric / 3.0;
  const double two_g = 2.0 * shear;
  double s_xx = sxx + p_n + two_g * (dxx - third);
  double s_yy = syy + p_n + two_g * (dyy - third);
  double s_zz = szz + p_n + two_g * (-third);
  double s_xy = sxy + two_g * dxy;
  const double q_trial = std::sqrt(1.5 * (s_xx * s_xx + s_yy * s_yy + s_zz * s_zz + 2.0 * s_xy * s_xy));
  const double m2 = pr.critical_state_ratio * pr.critical_state_ratio;
  const double pc_n = preconsolidation;
  const double f_trial = q_trial * q_trial + m2 * p_trial * (p_trial - pc_n);
  specific_volume = v * std::exp(-compression);
  std::uint8_t mode = 0;
  double p = p_trial;
  double scale = 1.0;
  if (f_trial > 0.0 && p_trial > 0.0) {
    const double a = v / pr.kappa;
    const double c = v / (pr.lambda - pr.kappa);
    // Newton on (dgamma, x = deps_v^p) for the two return equations, from the trial state; it converges in a
    // few iterations for the increments of an explicit scheme. Should it fail (non-finite, dgamma < 0, no
    // convergence), the bracketed solve below takes over.
    double y = 0.0;
    ReturnState state;
    if (!newton_return(p_trial, q_trial, pc_n, a, c, m2, shear, state, y)) {
      // F(y) with y = 6 G dgamma: F(0) = f_trial > 0 and F -> -M^2 p^2 < 0 as y grows (q -> 0, p -> p_c / 2).
      auto yield_at = [&](double y_try, ReturnState& state_try) {
        state_try = volumetric_state(y_try / (6.0 * shear), p_trial, pc_n, a, c, m2);
        const double q = q_trial / (1.0 + y_try);
        return q * q + m2 * state_try.p * (state_try.p - state_try.pc);
      };
      double y_lo = 0.0;
      double f_lo = f_trial;
      double y_hi = 1e-6;
      double f_hi = yield_at(y_hi, state);
      for (int k = 0; k < 200 && f_hi > 0.0; ++k) {
        y_lo = y_hi;
        f_lo = f_hi;
        y_hi *= 2.0;
        f_hi = yield_at(y_hi, state);
      }
      // Illinois false position on the bracket [y_lo, y_hi].
      const double tolerance = 1e-14 * m2 * pc_n * pc_n;
      y = y_hi;
      int side = 0;
      for (int k = 0; k < 200; ++k) {
        y = (y_lo * f_hi - y_hi * f_lo) / (f_hi - f_lo);
        const double f = yield_at(y, state);
        if (std::abs(f) <= tolerance || y_hi - y_lo <= 1e-15 * y_hi) break;
        if ((f > 0.0) == (f_lo > 0.0)) {
          y_lo = y;
          f_lo = f;
          if (side == -1) f_hi *= 0.5;
          side = -1;
        } else {
          y_hi = y;
          f_hi = f;
          if (side == 1) f_lo *= 0.5;
          side = 1;
        }
      }
      yield_at(y, state);
    }
    p = state.p;
    preconsolidation = state.pc;
    scale = 1.0 / (1.0 + y);
    mode = plastic_state::shear_now;
  }
  sxx = s_xx * scale - p;
  syy = s_yy * scale - p;
  szz = s_zz * scale - p;
  sxy = s_xy * scale;
  return mode;
}

}  // namespace demfdm::fdm
