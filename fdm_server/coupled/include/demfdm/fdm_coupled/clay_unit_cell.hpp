#pragma once
#include "demfdm/fdm/model.hpp"
#include "demfdm/fdm/unit_cell.hpp"
#include "demfdm/fdm_config/unit_cell_scene.hpp"

namespace demfdm::fdm_coupled {

// The clay of the unit cell, ready to be coupled: grid with the column bore, materials, initial stresses
// (gravity with K0 plus the surcharge), the standard cell boundaries with the footing at rest.
struct ClayUnitCell {
  fdm::FdmModel model;
  fdm::UnitCellMesh mesh;
};

// Without a column (cell.column_length = 0) the cell is a plain block: no interface nodes.
ClayUnitCell build_clay_unit_cell(const fdm_config::UnitCellScene& scene);

}  // namespace demfdm::fdm_coupled
