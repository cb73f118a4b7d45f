#include "demfdm/common/run_metadata.hpp"

#include "demfdm/common/text_hash.hpp"
#include "demfdm/common/version.hpp"

namespace demfdm {

namespace {
constexpr const char* kTextInDataset = "(in dataset /scenario_text)";
}

void stamp_run_metadata(H5File& file, const ScenarioTable& scenario, const std::string& role) {
  file.set_string_attribute("/", "code_version", code_version());
  file.set_string_attribute("/", "role", role);
  file.set_string_attribute("/", "scenario_source", scenario.source_name());
  file.set_string_attribute("/", "scenario_hash", hash_hex(scenario.text_hash()));
  if (scenario.text().size() <= H5File::kMaxStringAttributeBytes) {
    file.set_string_attribute("/", "scenario_text", scenario.text());
  } else {
    file.write_string_dataset("/scenario_text", scenario.text());
    file.set_string_attribute("/", "scenario_text", kTextInDataset);
  }
}

std::string read_scenario_text(const H5File& file) {
  std::string text = file.read_string_attribute("/", "scenario_text");
  if (text == kTextInDataset && file.exists("/scenario_text")) text = file.read_string_dataset("/scenario_text");
  return text;
}

}  // namespace demfdm
