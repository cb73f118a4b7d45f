#include <gtest/gtest.h>

#include <cmath>

#include "demfdm/fdm_coupled/bulging_profile.hpp"

namespace demfdm::fdm_coupled {
namespace {

constexpr double kB = 0.006;  // column half-width (m)

// A column side of n + 1 nodes from y = 0 (bottom) to y = height (top), with outward displacement u(depth).
template <typename U>
void make_side(int n, double height, U u, std::vector<double>& x, std::vector<double>& y) {
  x.clear();
  y.clear();
  for (int i = 0; i <= n; ++i) {
    const double yi = height * i / n;
    y.push_back(yi);
    x.push_back(kB + u(height - yi));
  }
}

TEST(BulgingProfile, WindowMeanOfALinearProfileIsItsValueAwayFromTheEnds) {
  std::vector<double> x, y;
  make_side(40, 0.4, [](double d) { return 1e-3 + 2e-3 * d; }, x, y);
  const auto p = window_averaged_bulging(x, y, kB, 0.05);
  ASSERT_EQ(p.depth.size(), 41u);
  for (std::size_t i = 0; i < p.depth.size(); ++i) {
    if (p.depth[i] < 0.025 || p.depth[i] > 0.375) continue;  // clipped windows are not centred
    EXPECT_NEAR(p.displacement[i], 1e-3 + 2e-3 * p.depth[i], 1e-15) << "depth " << p.depth[i];
  }
  EXPECT_NEAR(p.depth.front(), 0.0, 1e-15);
  EXPECT_NEAR(p.depth.back(), 0.4, 1e-15);
}

TEST(BulgingProfile, ANodeByNodeZigZagAveragesOutOverTwoNodeSpacings) {
  // u = m + a (-1)^i: the piecewise-linear zig-zag integrates to m over any window of two node spacings
  // centred on a node (the triangles above and below m cancel).
  const int n = 32;
  const double h = 0.4 / n, m = 0.5e-3, a = 0.4e-3;
  std::vector<double> x, y;
  for (int i = 0; i <= n; ++i) {
    y.push_back(h * i);
    x.push_back(kB + m + ((i % 2) ? a : -a));
  }
  const auto p = window_averaged_bulging(x, y, kB, 2.0 * h);
  for (std::size_t i = 1; i + 1 < p.depth.size(); ++i) EXPECT_NEAR(p.displacement[i], m, 1e-15);
}

TEST(BulgingProfile, ZeroWindowReturnsTheNodeValuesInDepthOrder) {
  const std::vector<double> y = {0.1, 0.3, 0.0, 0.2};  // unordered, as a caller may hand them
  const std::vector<double> x = {kB + 1e-3, kB + 3e-3, kB + 0.0, kB + 2e-3};
  const auto p = window_averaged_bulging(x, y, kB, 0.0);
  ASSERT_EQ(p.depth.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(p.depth[i], 0.1 * static_cast<double>(i), 1e-15);
    EXPECT_NEAR(p.displacement[i], 3e-3 - 1e-3 * static_cast<double>(i), 1e-15);
  }
}

TEST(BulgingProfile, SummaryOfAParabolicBulge) {
  // u = u0 (1 - ((d - d0) / c)^2) for |d - d0| < c, else 0: largest u0 at d0, above half of it down to
  // d0 + c / sqrt(2).
  const double u0 = 1e-3, d0 = 0.08, c = 0.06;
  std::vector<double> x, y;
  make_side(400, 0.4, [&](double d) { const double s = (d - d0) / c; return std::abs(s) < 1 ? u0 * (1 - s * s) : 0.0; },
            x, y);
  const auto s = summarize_bulging(window_averaged_bulging(x, y, kB, 0.0));
  EXPECT_NEAR(s.max_bulging, u0, 1e-12);
  EXPECT_NEAR(s.depth_of_max_bulging, d0, 1e-12);
  EXPECT_NEAR(s.bulging_depth, d0 + c / std::sqrt(2.0), 0.4 / 400);
}

TEST(BulgingProfile, NoOutwardMovementGivesZeros) {
  std::vector<double> x, y;
  make_side(10, 0.4, [](double) { return -1e-4; }, x, y);
  const auto s = summarize_bulging(window_averaged_bulging(x, y, kB, 0.05));
  EXPECT_EQ(s.max_bulging, 0.0);
  EXPECT_EQ(s.bulging_depth, 0.0);
}

// The roughness measure: a linear profile has no second difference; a smooth Gaussian bulge of width c on n
// zones has RMS second difference ~ (h / c)^2 of its peak, here well under 0.1 of its mean; a node-by-node
// zig-zag of amplitude a about a mean m has |second difference| 4 a at every inner node: 4 a / m exactly.
TEST(BulgingProfile, RoughnessSeparatesASmoothBulgeFromANodeScaleZigZag) {
  std::vector<double> x, y;
  make_side(64, 0.4, [](double d) { return 1e-3 + 2e-3 * d; }, x, y);
  EXPECT_NEAR(bulging_roughness(x, y, kB), 0.0, 1e-9);
  make_side(64, 0.4, [](double d) { return 1e-3 * std::exp(-std::pow((d - 0.1) / 0.06, 2)); }, x, y);
  EXPECT_LT(bulging_roughness(x, y, kB), 0.1);
  int k = 0;
  make_side(64, 0.4, [&](double) { return 5e-4 + ((k++ % 2) ? 1e-4 : -1e-4); }, x, y);
  EXPECT_NEAR(bulging_roughness(x, y, kB), 4.0 * 1e-4 / (5e-4 - 1e-4 / 65.0), 1e-9);  // 33 low nodes, 32 high
  make_side(4, 0.4, [](double) { return -1e-4; }, x, y);
  EXPECT_TRUE(std::isnan(bulging_roughness(x, y, kB)));  // no outward bulge
}

TEST(BulgingProfile, RejectsMismatchedInputAndNegativeWindow) {
  EXPECT_THROW(window_averaged_bulging({1.0, 2.0}, {0.0}, kB, 0.01), std::invalid_argument);
  EXPECT_THROW(window_averaged_bulging({1.0}, {0.0}, kB, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace demfdm::fdm_coupled
