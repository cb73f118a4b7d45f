#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "demfdm/dem/inertial_number.hpp"

namespace demfdm::dem {
namespace {

TEST(InertialNumber, ClosedFormAndScaling) {
  // I = gamma_dot d sqrt(rho / p): 0.75 1/s, 1.25 mm grains of 2650 kg/m^3 under 100 kPa.
  const double i = inertial_number(0.75, 1.25e-3, 2650.0, 1.0e5);
  EXPECT_NEAR(i, 0.75 * 1.25e-3 * std::sqrt(2650.0 / 1.0e5), 1e-18);
  // Linear in rate and size, inverse square root in pressure; the sign of the rate does not matter.
  EXPECT_NEAR(inertial_number(1.5, 1.25e-3, 2650.0, 1.0e5), 2.0 * i, 1e-18);
  EXPECT_NEAR(inertial_number(0.75, 2.5e-3, 2650.0, 1.0e5), 2.0 * i, 1e-18);
  EXPECT_NEAR(inertial_number(0.75, 1.25e-3, 2650.0, 4.0e5), 0.5 * i, 1e-18);
  EXPECT_EQ(inertial_number(-0.75, 1.25e-3, 2650.0, 1.0e5), i);
}

TEST(InertialNumber, NoConfinementGivesZero) {
  EXPECT_EQ(inertial_number(0.75, 1.25e-3, 2650.0, 0.0), 0.0);
  EXPECT_EQ(inertial_number(0.75, 1.25e-3, 2650.0, -5.0), 0.0);
}

TEST(InertialNumber, RejectsBadInput) {
  EXPECT_THROW(inertial_number(std::nan(""), 1e-3, 2650.0, 1e5), std::invalid_argument);
  EXPECT_THROW(inertial_number(1.0, -1e-3, 2650.0, 1e5), std::invalid_argument);
  EXPECT_THROW(inertial_number(1.0, 1e-3, -1.0, 1e5), std::invalid_argument);
}

}  // namespace
}  // namespace demfdm::dem
