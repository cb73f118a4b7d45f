#include "demfdm/fdm_coupled/clay_unit_cell.hpp"

#include "demfdm/fdm/boundary_conditions.hpp"
#include "demfdm/fdm/grid_distortion.hpp"
#include "demfdm/fdm/grid_generation.hpp"
#include "demfdm/fdm/initial_stress.hpp"

namespace demfdm::fdm_coupled {

fdm::UnitCellMesh make_untreated_cell_mesh(const fdm::UnitCellGeometry& g) {
  // The whole cell is one block; the x = 0 edge is the cell's symmetry axis.
  fdm::UnitCellMesh mesh;
  const auto x = fdm::graded_lines(0.0, g.cell_half_width, g.zones_across + g.zones_under_column, 1.0);
  const auto y = fdm::graded_lines(0.0, g.height, g.zones_along_column, 1.0);
  mesh.grid = fdm::make_rectangular_grid(x, y);
  mesh.top_nodes = fdm::nodes_at_y(mesh.grid, g.height);
  mesh.base_nodes = fdm::nodes_at_y(mesh.grid, 0.0);
  mesh.outer_nodes = fdm::nodes_at_x(mesh.grid, g.cell_half_width);
  mesh.axis_nodes = fdm::nodes_at_x(mesh.grid, 0.0);
  if (g.distortion != 0.0) {
    fdm::distort_interior_nodes(mesh.grid, g.distortion, g.distortion_seed);
    fdm::validate_grid(mesh.grid);
  }
  return mesh;
}

ClayUnitCell build_clay_unit_cell(const UnitCellScene& scene) {
  ClayUnitCell cell;
  const fdm::UnitCellGeometry& g = scene.grid;
  cell.mesh = scene.cell.has_column() ? fdm::make_unit_cell_mesh(g) : make_untreated_cell_mesh(g);
  cell.model = fdm::make_model(cell.mesh.grid);
  auto& m = cell.model;
  const auto zones = fdm::all_zones(m);
  const auto& clay = scene.clay;
  switch (clay.model) {
    case ClayModel::elastic: fdm::assign_elastic(m, zones, clay.elastic, clay.density); break;
    case ClayModel::mohr_coulomb: fdm::assign_mohr_coulomb(m, zones, clay.mohr_coulomb, clay.density); break;
    case ClayModel::modified_cam_clay: fdm::assign_cam_clay(m, zones, clay.cam_clay, clay.density); break;
  }
  m.settings.local_damping = clay.local_damping;
  m.settings.gravity_y = -clay.gravity;
  fdm::set_gravity_stress(m, zones, scene.cell.height, clay.initial_vertical_stress, clay.k0);
  if (clay.model == ClayModel::modified_cam_clay) {
    fdm::set_cam_clay_state(m, zones, clay.overconsolidation_ratio, 0.0, clay.initial_void_ratio);
    if (clay.pore_fluid_stiffness > 0.0) fdm::set_pore_fluid(m, zones, clay.pore_fluid_stiffness);
  }
  fdm::apply_unit_cell_boundaries(m, cell.mesh, 0.0);
  // The surcharge acts on the clay's free top through the footing at rest: the footing carries it from
  // the first cycle, so no pressure edge is needed (the top nodes are held in y).
  return cell;
}

}  // namespace demfdm::fdm_coupled
