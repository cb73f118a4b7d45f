#include "demfdm/dem_config/table_ownership.hpp"

namespace demfdm::dem_config {

const TableOwnership& coupled_table_ownership() {
  static const TableOwnership ownership{{"dem"}, {}};
  return ownership;
}

}  // namespace demfdm::dem_config
