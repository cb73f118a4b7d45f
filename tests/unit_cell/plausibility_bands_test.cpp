// The closed-form plausibility bands of a stone column (unit_cell/: Priebe 1995, Hughes & Withers 1974, and the
// Modified Cam Clay undrained strength they need) against hand numbers from their sources and independent forms.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "demfdm/unit_cell/cam_clay_undrained_strength.hpp"
#include "demfdm/unit_cell/hughes_withers_limit.hpp"
#include "demfdm/unit_cell/priebe_improvement.hpp"

namespace demfdm {
namespace {

// Issue 12's hand numbers at the laboratory cell's a_s = 0.04: the round-disk gravel's 27.4 deg and 45 deg.
TEST(PriebeImprovement, IssueHandNumbersAtTheCellsAreaRatio) {
  const PriebeImprovement weak = priebe_basic_improvement(0.04, 27.4);
  EXPECT_NEAR(weak.improvement_factor, 1.10, 0.005);
  EXPECT_NEAR(weak.stress_concentration_ratio, 3.5, 0.05);
  const PriebeImprovement strong = priebe_basic_improvement(0.04, 45.0);
  EXPECT_NEAR(strong.improvement_factor, 1.26, 0.005);
  EXPECT_NEAR(strong.stress_concentration_ratio, 7.5, 0.05);
}

// VERIFICATION.md (Priebe's chart values at phi_c = 40 deg): n0 = 1.53 at a_s = 0.10, 2.18 at a_s = 0.20; and
// the stress concentration ratio in its reduced form m = (5 - a_s) / (4 K_ac (1 - a_s)), K_ac = 1 / K_p with
// K_p from the sine form (an independent spelling of the same Rankine coefficient).
TEST(PriebeImprovement, ChartValuesAndTheReducedStressRatio) {
  EXPECT_NEAR(priebe_basic_improvement(0.10, 40.0).improvement_factor, 1.53, 0.005);
  EXPECT_NEAR(priebe_basic_improvement(0.20, 40.0).improvement_factor, 2.18, 0.005);
  for (const double phi : {30.0, 42.1, 45.0}) {
    for (const double a : {0.04, 0.15, 0.3}) {
      const double s = std::sin(phi * std::numbers::pi / 180.0);
      const double k_active = (1.0 - s) / (1.0 + s);
      const PriebeImprovement p = priebe_basic_improvement(a, phi);
      EXPECT_NEAR(p.active_earth_pressure_coefficient, k_active, 1e-12);
      EXPECT_NEAR(p.stress_concentration_ratio, (5.0 - a) / (4.0 * k_active * (1.0 - a)), 1e-9);
      // The mean stress a m + (1 - a) over the soil's is n0.
      EXPECT_NEAR(a * p.stress_concentration_ratio + (1.0 - a), p.improvement_factor, 1e-12);
    }
  }
}

TEST(PriebeImprovement, RefusesInputOutsideItsRange) {
  EXPECT_THROW(priebe_basic_improvement(0.0, 40.0), std::invalid_argument);
  EXPECT_THROW(priebe_basic_improvement(1.0, 40.0), std::invalid_argument);
  EXPECT_THROW(priebe_basic_improvement(0.1, 0.0), std::invalid_argument);
  EXPECT_THROW(priebe_basic_improvement(0.1, 90.0), std::invalid_argument);
}

// phi_c = 30 deg gives K_p = 3 exactly: sigma'_r0 = 50 kPa, c_u = 20 kPa -> 3 (50 + 80) = 390 kPa.
TEST(HughesWithersLimit, HandNumberAtThirtyDegrees) {
  const HughesWithersLimit h = hughes_withers_limit(30.0, 50.0e3, 20.0e3);
  EXPECT_NEAR(h.passive_earth_pressure_coefficient, 3.0, 1e-12);
  EXPECT_NEAR(h.limit_radial_stress, 130.0e3, 1e-6);
  EXPECT_NEAR(h.limit_vertical_stress, 390.0e3, 1e-6);
  // K_p = tan^2(45 + phi / 2), the other Rankine form.
  const double t = std::tan((45.0 + 21.05) * std::numbers::pi / 180.0);
  EXPECT_NEAR(hughes_withers_limit(42.1, 0.0, 1.0).passive_earth_pressure_coefficient, t * t, 1e-9);
  EXPECT_THROW(hughes_withers_limit(0.0, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(hughes_withers_limit(40.0, -1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(hughes_withers_limit(40.0, 1.0, std::nan("")), std::invalid_argument);
}

// At p'c = 2 p'0 the undrained path of MCC rises at constant p' (elastic, no shear-volume coupling) to the
// ellipse's top, which is on the critical state line: p'_f = p'0, c_u = M p'0 / 2, whatever lambda and kappa.
TEST(CamClayUndrainedStrength, LightlyOverconsolidatedAtRatioTwoFailsAtItsOwnMeanStress) {
  for (const double kappa : {0.01, 0.04, 0.1}) {
    const CamClayUndrainedStrength s = cam_clay_undrained_strength(0.19, kappa, 0.89, 80.0e3, 160.0e3);
    EXPECT_NEAR(s.failure_mean_stress, 80.0e3, 1e-6);
    EXPECT_NEAR(s.undrained_strength, 0.445 * 80.0e3, 1e-6);
  }
}

// Independent form: the specific volumes themselves, for an arbitrary N. v0 = N - lambda ln p'c + kappa
// ln(p'c / p'0); on the CSL v = Gamma - lambda ln p'_f, Gamma = N - (lambda - kappa) ln 2; undrained v_f = v0.
TEST(CamClayUndrainedStrength, MatchesTheVolumeBalanceOfTheCriticalStateLine) {
  const double lambda = 0.19, kappa = 0.04, M = 0.89, N = 3.1;
  for (const double ratio : {1.0, 1.1, 1.5, 3.0, 8.0}) {
    const double p0 = 84.0, pc = ratio * p0;  // kPa: the volumes' ln p is in kPa
    const double v0 = N - lambda * std::log(pc) + kappa * std::log(pc / p0);
    const double gamma = N - (lambda - kappa) * std::log(2.0);
    const double pf = std::exp((gamma - v0) / lambda);
    const CamClayUndrainedStrength s = cam_clay_undrained_strength(lambda, kappa, M, p0 * 1e3, pc * 1e3);
    EXPECT_NEAR(s.failure_mean_stress / (pf * 1e3), 1.0, 1e-12) << ratio;
    EXPECT_NEAR(s.undrained_strength, 0.5 * M * pf * 1e3, 1e-6) << ratio;
  }
}

// The main job's kaolin ([clay.mcc]: lambda 0.19, kappa 0.04, M 0.89) on its K0-NC line (K0 = 0.760) at
// sigma'_v = 100 kPa: p'0 = 100 (1 + 2 0.76) / 3 = 84.0 kPa, q0 = 24.0 kPa, p'c = 84 + 24^2 / (0.89^2 84) =
// 92.66 kPa; Lambda = 0.7895, p'_f = 84 (92.66 / 168)^0.7895 = 52.51 kPa, c_u = 23.37 kPa (c_u / sigma'_v =
// 0.23, the usual range of normally consolidated kaolin, 0.2-0.3: Wood 1990, sec. 10.3).
TEST(CamClayUndrainedStrength, HandNumberForTheKaolinBedAtHundredKilopascal) {
  const CamClayUndrainedStrength s = cam_clay_undrained_strength(0.19, 0.04, 0.89, 84.0e3, 92.657e3);
  EXPECT_NEAR(s.plastic_volumetric_ratio, 0.78947, 1e-5);
  EXPECT_NEAR(s.failure_mean_stress, 52.51e3, 20.0);
  EXPECT_NEAR(s.undrained_strength, 23.37e3, 10.0);
  EXPECT_THROW(cam_clay_undrained_strength(0.19, 0.2, 0.89, 84.0e3, 92.0e3), std::invalid_argument);
  EXPECT_THROW(cam_clay_undrained_strength(0.19, 0.04, 0.89, 84.0e3, 80.0e3), std::invalid_argument);
}

}  // namespace
}  // namespace demfdm
