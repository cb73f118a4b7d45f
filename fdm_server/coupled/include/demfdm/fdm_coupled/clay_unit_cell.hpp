#pragma once
#include <cstdint>
#include <vector>

#include "demfdm/fdm/model.hpp"
#include "demfdm/fdm/unit_cell.hpp"
#include "demfdm/fdm_config/unit_cell_scene.hpp"

namespace demfdm::fdm_coupled {

// The clay of the unit cell, ready to be coupled: grid with the column bore, materials (a pore fluid when
// undrained), the initial state of clay_settings.hpp (effective K0 stresses under self-weight, hydrostatic pore
// pressure, Cam clay p_c from the bed's largest past state), the standard cell boundaries with the footing at
// rest.
struct ClayUnitCell {
  fdm::FdmModel model;
  fdm::UnitCellMesh mesh;
  // The pore pressure each zone started with (hydrostatic, water table at the surface): the excess pore
  // pressure is model.zones.pore_pressure minus this.
  std::vector<double> hydrostatic_pore_pressure;
  std::vector<std::int32_t> zones_under_plate;  // the top row: zones with an edge on the footing (column-only
                                                // footing on a column: on the clay's surface)
  // The footing (loading.footing): the clay nodes it moves (whole cell: the whole top; column only: the top
  // nodes with x <= b of an untreated cell, none beside a column, whose plate is the DEM side's) and its width.
  std::vector<std::int32_t> footing_nodes;
  double footing_width = 0.0;
  // A continuum column (column.model = "continuum", make_continuum_column_mesh): its zones, those of its top row
  // (their stress is the footing's load on the column: continuum_column_load.hpp) and the column side's nodes
  // from the top down (its bulging). Empty for a DEM column or none.
  std::vector<std::int32_t> column_zones, column_top_zones, column_side_nodes;
};

// Without a column (cell.column_length = 0) the cell is a plain block: no interface nodes. With a continuum
// column the bore is filled with its zones (its material, the clay's K0 stresses at its own density, drained):
// one grid, no interface either.
ClayUnitCell build_clay_unit_cell(const fdm_config::UnitCellScene& scene);

// The cell's mesh alone (the grid's lines and the node lists), as build_clay_unit_cell makes it: what a
// resumed run needs besides the model it reads from its checkpoint.
fdm::UnitCellMesh clay_unit_cell_mesh(const fdm_config::UnitCellScene& scene);

}  // namespace demfdm::fdm_coupled
