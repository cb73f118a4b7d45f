#include "demfdm/fdm_config/column_settings.hpp"

#include <numbers>

namespace demfdm::fdm_config {

ColumnSettings read_column_settings(const std::optional<ScenarioTable>& column, const UnitCellDimensions& cell) {
  ColumnSettings s;
  if (!column) return s;
  const std::string model = column->string("model", "dem", {"dem", "elastic_continuum", "continuum"});
  s.model = model == "continuum"           ? ColumnModel::continuum
            : model == "elastic_continuum" ? ColumnModel::elastic_continuum
                                           : ColumnModel::dem;
  if (s.model == ColumnModel::elastic_continuum) {
    if (column->contains("elastic")) column->ignore("elastic");  // the stand-in DEM side's table
    if (column->contains("friction_angle")) {
      throw column->error("friction_angle", "applies to a granular column (column.model = \"dem\"): an elastic "
                                            "column has none");
    }
  }
  if (!s.is_continuum()) {
    if (column->contains("continuum")) column->ignore("continuum");  // kept to switch to, as unused clay tables
    // The engine's Mohr-Coulomb range (material_parameters.cpp), so one angle serves both column models.
    if (column->contains("friction_angle")) s.friction_angle_deg = column->real("friction_angle", RealRange::open(0.0, 85.0));
    return s;
  }
  if (column->contains("friction_angle")) {
    throw column->error("friction_angle", "is given by 'column.continuum.friction_angle' when column.model = "
                                          "\"continuum\" (one angle, the continuum's)");
  }
  if (!cell.has_column()) {
    throw column->error("model", "= \"continuum\" needs a column: set cell.column_length > 0");
  }
  const ScenarioTable continuum = column->table("continuum");
  s.continuum = read_material_parameters(continuum, fdm::ConstitutiveModel::mohr_coulomb);
  if (s.continuum.pore_fluid_stiffness != 0.0) {
    throw continuum.error("pore_fluid_stiffness", "must be 0: the gravel column drains freely (allowed: 0 or absent)");
  }
  if (!(s.continuum.mohr_coulomb.friction_angle > 0.0)) {
    throw continuum.error("friction_angle", "= 0: a granular column needs a friction angle (allowed 0 < phi < 85 deg)");
  }
  s.friction_angle_deg = s.continuum.mohr_coulomb.friction_angle * 180.0 / std::numbers::pi;
  s.continuum_density = continuum.real("density", RealRange::open(0.0, 30000.0));
  return s;
}

}  // namespace demfdm::fdm_config
