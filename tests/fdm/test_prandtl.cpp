#include <gtest/gtest.h>

#include <numbers>

#include "prandtl_case.hpp"

namespace demfdm::fdm {
namespace {

constexpr double kPrandtlFactor = 2.0 + std::numbers::pi;

TEST(prandtl, limit_load_within_three_percent_and_converging_with_refinement) {
  const test::PrandtlResult coarse = test::run_prandtl(1);
  const test::PrandtlResult fine = test::run_prandtl(2);
  const double coarse_error = std::abs(coarse.bearing_factor / kPrandtlFactor - 1.0);
  const double fine_error = std::abs(fine.bearing_factor / kPrandtlFactor - 1.0);
  std::printf("prandtl: default grid %lld zones q/c_u %.4f (error %.4f); fine grid %lld zones q/c_u %.4f (error %.4f)\n",
              static_cast<long long>(coarse.zones), coarse.bearing_factor, coarse_error,
              static_cast<long long>(fine.zones), fine.bearing_factor, fine_error);
  EXPECT_LT(coarse_error, 0.03);
  EXPECT_LT(fine_error, coarse_error);
}

}  // namespace
}  // namespace demfdm::fdm
