#pragma once
#include <string>

#include "demfdm/common/h5_file.hpp"
#include "demfdm/common/scenario_table.hpp"

namespace demfdm {

// Stamps the provenance every output file carries, as attributes of the root group "/":
//   code_version    demfdm::code_version() (project version and git description)
//   scenario_source file path or built-in scene name
//   scenario_hash   fnv1a_64 of the scenario text, 16 hex digits (the value compared in the handshake)
//   scenario_text   the raw scenario text; when longer than an attribute may hold it is written to the
//                   string dataset /scenario_text instead and the attribute says so
//   role            what wrote the file, e.g. "dem", "fdm", "coupled"
void stamp_run_metadata(H5File& file, const ScenarioTable& scenario, const std::string& role);

// The scenario text stored by stamp_run_metadata (from the attribute or the dataset).
std::string read_scenario_text(const H5File& file);

}  // namespace demfdm
