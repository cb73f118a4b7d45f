#include "demfdm/dem_config/refused_key.hpp"

#include <fmt/format.h>

namespace demfdm::dem_config {

void refuse_other_spelling(const ScenarioTable& table, std::string_view key, std::string_view accepted) {
  if (table.contains(key)) {
    throw table.error(key, fmt::format("is not read: did you mean '{}'? (one spelling in standalone and coupled "
                                       "scenes)", accepted));
  }
}

void refuse_key(const ScenarioTable& table, std::string_view key, std::string_view why) {
  if (table.contains(key)) throw table.error(key, why);
}

}  // namespace demfdm::dem_config
