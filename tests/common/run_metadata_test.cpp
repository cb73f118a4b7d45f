#include "demfdm/common/run_metadata.hpp"

#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "demfdm/common/text_hash.hpp"
#include "demfdm/common/version.hpp"

namespace demfdm {
namespace {

TEST(RunMetadata, StampsVersionScenarioAndHash) {
  const std::string path = "run_metadata.h5";
  const std::string text = "[dem]\nradius = 0.01\n";
  const auto scenario = ScenarioTable::from_string(text, "built-in:unit_cell");
  {
    H5File file = H5File::create(path);
    stamp_run_metadata(file, scenario, "dem");
  }
  const H5File file = H5File::open_read_only(path);
  EXPECT_EQ(file.read_string_attribute("/", "code_version"), std::string(code_version()));
  EXPECT_EQ(file.read_string_attribute("/", "role"), "dem");
  EXPECT_EQ(file.read_string_attribute("/", "scenario_source"), "built-in:unit_cell");
  EXPECT_EQ(file.read_string_attribute("/", "scenario_hash"), hash_hex(fnv1a_64(text)));
  EXPECT_EQ(read_scenario_text(file), text);
  std::remove(path.c_str());
}

TEST(RunMetadata, LongScenarioTextGoesToADataset) {
  const std::string path = "run_metadata_long.h5";
  std::string text;
  while (text.size() <= H5File::kMaxStringAttributeBytes) text += "# comment line to make the scenario long\n";
  const auto scenario = ScenarioTable::from_string(text, "long.toml");
  {
    H5File file = H5File::create(path);
    stamp_run_metadata(file, scenario, "fdm");
  }
  const H5File file = H5File::open_read_only(path);
  EXPECT_TRUE(file.exists("/scenario_text"));
  EXPECT_EQ(read_scenario_text(file), text);
  EXPECT_EQ(file.read_string_attribute("/", "scenario_hash"), hash_hex(fnv1a_64(text)));
  std::remove(path.c_str());
}

}  // namespace
}  // namespace demfdm
