#pragma once
#include <string>
#include <vector>

namespace demfdm::dem_config {

// Which tables of a coupled scenario the DEM side owns (dem_server/README.md, "Table ownership"): a table is
// owned by the side that validates its keys, refusing any it does not read. Tables both sides read (cell,
// loading, coupling) are owned by the orchestrator's shared list: there each side validates the keys it
// reads and may not refuse the rest. `dem_server validate --print-owned-tables` prints `owned`, one per line.
struct TableOwnership {
  std::vector<std::string> owned;             // top-level tables, every key of which the DEM side validates
  std::vector<std::string> shared_keys_read;  // dotted keys the DEM side reads in the shared tables
};

// The DEM side's: owns [dem] (and its sub-tables); reads no key of the shared tables (the cell's geometry and
// thickness come with the interface definition, the footing's motion with the node velocities).
const TableOwnership& coupled_table_ownership();

}  // namespace demfdm::dem_config
