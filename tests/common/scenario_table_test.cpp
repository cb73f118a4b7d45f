#include "demfdm/common/scenario_table.hpp"

#include <gtest/gtest.h>

namespace demfdm {
namespace {

TEST(ScenarioTable, ReadsTypedValues) {
  auto scenario = ScenarioTable::from_string("[dem]\ngravity = -9.81\ncycles = 10\n", "x.toml");
  const auto dem = scenario.table("dem");
  EXPECT_EQ(dem.real("gravity", RealRange::any()), -9.81);
  EXPECT_EQ(dem.integer("cycles", IntegerRange::positive()), 10);
  EXPECT_NO_THROW(scenario.finish());
}

}  // namespace
}  // namespace demfdm
