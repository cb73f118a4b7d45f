// Salencon (1969) circular hole in Mohr-Coulomb ground (VERIFICATION.md; Itasca's verification example):
// a = 1 m, G = 2.8 GPa, K = 3.9 GPa, c = 3.45 MPa, phi = 30 deg, p0 = 30 MPa, p_i = 0:
// sigma_re = 12.01 MPa, R0 = 1.735 m. Plastic radius and boundary stress within 2 %.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "demfdm/fdm/boundary_conditions.hpp"
#include "demfdm/fdm/grid_generation.hpp"
#include "demfdm/fdm/initial_stress.hpp"
#include "demfdm/fdm/measurement.hpp"
#include "demfdm/fdm/plastic_state.hpp"
#include "demfdm/fdm/solver.hpp"

namespace demfdm::fdm {
namespace {

struct LineFit {
  double constant = 0.0, slope = 0.0;  // y = constant + slope * t
};
LineFit least_squares(const std::vector<double>& t, const std::vector<double>& y) {
  double st = 0, sy = 0, stt = 0, sty = 0;
  const double n = static_cast<double>(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    st += t[i];
    sy += y[i];
    stt += t[i] * t[i];
    sty += t[i] * y[i];
  }
  const double slope = (n * sty - st * sy) / (n * stt - st * st);
  return {(sy - slope * st) / n, slope};
}

TEST(salencon, plastic_radius_and_boundary_stress_within_two_percent) {
  constexpr double a = 1.0, p0 = 30.0e6, c = 3.45e6;
  const double phi = 30.0 * std::numbers::pi / 180.0;
  const double kp = (1.0 + std::sin(phi)) / (1.0 - std::sin(phi));
  const double sigma_c = 2.0 * c * std::cos(phi) / (1.0 - std::sin(phi));
  const double sigma_re_exact = (2.0 * p0 - sigma_c) / (kp + 1.0);
  const double r0_exact =
      a * std::pow((2.0 / (kp + 1.0)) * (p0 + sigma_c / (kp - 1.0)) / (sigma_c / (kp - 1.0)), 1.0 / (kp - 1.0));
  ASSERT_NEAR(sigma_re_exact, 12.01e6, 0.01e6);
  ASSERT_NEAR(r0_exact, 1.735, 0.001);

  constexpr double outer = 25.0;
  const auto radii = join_lines(graded_lines(a, 2.6, 64, 1.0), graded_lines(2.6, outer, 32, 1.1));
  FdmModel m = make_model(make_quarter_annulus(radii, 24));
  assign_mohr_coulomb(m, all_zones(m), {3.9e9, 2.8e9, c, phi, 0.0, 1.0e9}, 2500.0);
  set_zone_stress(m, all_zones(m), -p0, -p0, -p0, 0.0);
  fix_nodes(m, nodes_at_y(m.grid, 0.0), fixity::y);
  fix_nodes(m, nodes_at_x(m.grid, 0.0), fixity::x);
  // The far field: the in-situ stress as a pressure on the outer face; the hole face is left free (p_i = 0).
  add_pressure(m, boundary_edges_where(
                      m.grid, [&](double x, double y) { return std::abs(std::hypot(x, y) - outer) < 1e-9; }, p0));
  const SolveResult r = solve(m, {.ratio_limit = 1e-7, .max_cycles = 200000});
  ASSERT_TRUE(r.converged) << r.ratio;

  // Polar stresses of each zone, compression positive as in the closed form.
  std::vector<double> inv_r2, yield_value, radial;
  double worst_plastic_profile = 0.0;
  for (std::int32_t z = 0; z < m.grid.zone_count(); ++z) {
    double cx = 0.0, cy = 0.0;
    zone_center(m.grid, z, cx, cy);
    const double rr = std::hypot(cx, cy);
    const double cc = cx * cx / (rr * rr), ss = cy * cy / (rr * rr), cs = cx * cy / (rr * rr);
    const StressTensor st = zone_total_stress(m, z);
    const double sr = -(cc * st.xx + ss * st.yy + 2.0 * cs * st.xy);
    const double stheta = -(ss * st.xx + cc * st.yy - 2.0 * cs * st.xy);
    const double f = stheta - kp * sr - sigma_c;  // = 0 on the yield surface, < 0 in the elastic zone
    if (rr < 1.6) {
      const double sr_exact = sigma_c / (kp - 1.0) * (std::pow(rr / a, kp - 1.0) - 1.0);
      worst_plastic_profile = std::max(worst_plastic_profile, std::abs(sr - sr_exact) / sigma_re_exact);
    }
    // Clearly elastic zones between the plastic zone and the outer boundary: the Kirsch-type field
    // A + B / r^2 of a hole in an elastic medium, fitted and extrapolated to where it reaches yield.
    if (rr > 2.0 && rr < 6.0) {
      inv_r2.push_back(1.0 / (rr * rr));
      yield_value.push_back(f);
      radial.push_back(sr);
    }
  }
  const LineFit f_fit = least_squares(inv_r2, yield_value);
  const LineFit sr_fit = least_squares(inv_r2, radial);
  const double r0 = std::sqrt(-f_fit.slope / f_fit.constant);
  const double sigma_re = sr_fit.constant + sr_fit.slope / (r0 * r0);
  // Cross-check with the plasticity indicators: every zone well inside R0 yielded, none well outside.
  int wrong_flags = 0;
  for (std::int32_t z = 0; z < m.grid.zone_count(); ++z) {
    double cx = 0.0, cy = 0.0;
    zone_center(m.grid, z, cx, cy);
    const double rr = std::hypot(cx, cy);
    const bool yielded_ever = m.zones.plastic[z] & plastic_state::shear_past;
    const bool yielding_now = m.zones.plastic[z] & plastic_state::shear_now;
    if ((rr < 0.95 * r0_exact && !yielded_ever) || (rr > 1.1 * r0_exact && yielding_now)) ++wrong_flags;
  }
  std::printf("salencon: %lld cycles, R0 %.4f m (exact %.4f), sigma_re %.4f MPa (exact %.4f), plastic sigma_r "
              "error %.4f, misflagged zones %d\n",
              static_cast<long long>(r.cycles), r0, r0_exact, sigma_re / 1e6, sigma_re_exact / 1e6,
              worst_plastic_profile, wrong_flags);
  EXPECT_NEAR(r0 / r0_exact, 1.0, 0.02);
  EXPECT_NEAR(sigma_re / sigma_re_exact, 1.0, 0.02);
  // Zone means against point values where sigma_r is steepest (at the hole): 3 %.
  EXPECT_LT(worst_plastic_profile, 0.03);
  EXPECT_EQ(wrong_flags, 0);
}

}  // namespace
}  // namespace demfdm::fdm
