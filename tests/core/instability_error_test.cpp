#include "demfdm/core/instability_error.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace demfdm {
namespace {

TEST(InstabilityError, ComparisonMessage) {
  const InstabilityError error(1234, "ball", 77, "overlap ratio", 0.142, ">", 0.1);
  EXPECT_STREQ(error.what(), "instability at cycle 1234: ball 77 overlap ratio 0.142 > 0.1");
  EXPECT_EQ(error.cycle(), 1234u);
  EXPECT_EQ(error.entity_kind(), "ball");
  EXPECT_EQ(error.entity_index(), 77u);
  EXPECT_EQ(error.quantity(), "overlap ratio");
  EXPECT_EQ(error.value(), 0.142);
}

TEST(InstabilityError, FreeFormAndNoIndex) {
  const InstabilityError nan_error(12, "zone", 1045, "velocity", std::nan(""), "is not finite");
  EXPECT_STREQ(nan_error.what(), "instability at cycle 12: zone 1045 velocity nan is not finite");
  const InstabilityError contact(99, "contact", std::nullopt, "overlap ratio", 0.3, ">", 0.1);
  EXPECT_STREQ(contact.what(), "instability at cycle 99: contact overlap ratio 0.3 > 0.1");
  EXPECT_FALSE(contact.entity_index().has_value());
}

TEST(InstabilityError, SixSignificantDigitsAndBaseClass) {
  const InstabilityError error(18446744073709551615ull, "zone", 3, "area", -1.23456789e-7, "<=", 0.0);
  EXPECT_STREQ(error.what(), "instability at cycle 18446744073709551615: zone 3 area -1.23457e-07 <= 0");
  const std::runtime_error& base = error;
  EXPECT_STREQ(base.what(), error.what());
}

}  // namespace
}  // namespace demfdm
