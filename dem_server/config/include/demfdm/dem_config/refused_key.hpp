#pragma once
#include <string_view>

#include "demfdm/common/scenario_table.hpp"

namespace demfdm::dem_config {

// One spelling per concept: a key that names a concept read under another name elsewhere (e.g. the standalone
// scene's loading.plate_velocity, read as loading.footing_velocity in every scene) is refused when present,
// naming the accepted key: "key 'loading.plate_velocity' is not read: did you mean 'loading.footing_velocity'?".
// `accepted` is the full dotted key.
void refuse_other_spelling(const ScenarioTable& table, std::string_view key, std::string_view accepted);

// A key of one scene kind present in the other (e.g. dem.thickness in a coupled scene, whose thickness is the
// cell's): refused when present with `why` ("applies to standalone scenes only: ...").
void refuse_key(const ScenarioTable& table, std::string_view key, std::string_view why);

}  // namespace demfdm::dem_config
