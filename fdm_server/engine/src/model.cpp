#include "demfdm/fdm/model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace demfdm::fdm {

FdmModel make_model(Grid grid) {
  validate_grid(grid);
  const auto n = static_cast<std::size_t>(grid.node_count());
  const auto nz = static_cast<std::size_t>(grid.zone_count());
  std::vector<std::uint8_t> used(n, 0);
  for (std::int32_t id : grid.zone_nodes) used[static_cast<std::size_t>(id)] = 1;
  for (std::size_t i = 0; i < n; ++i) {
    if (!used[i]) throw std::invalid_argument("grid: node " + std::to_string(i) + " belongs to no zone");
  }
  FdmModel m;
  m.nodes.x = grid.x;
  m.nodes.y = grid.y;
  for (auto* v : {&m.nodes.vx, &m.nodes.vy, &m.nodes.ux, &m.nodes.uy, &m.nodes.fx, &m.nodes.fy, &m.nodes.mass,
                  &m.nodes.gravity_mass, &m.nodes.load_fx, &m.nodes.load_fy, &m.nodes.coupling_fx,
                  &m.nodes.coupling_fy, &m.nodes.extra_stiffness, &m.nodes.fixed_vx, &m.nodes.fixed_vy}) {
    v->assign(n, 0.0);
  }
  m.nodes.fixity.assign(n, 0);
  for (auto* v : {&m.zones.sxx, &m.zones.syy, &m.zones.szz, &m.zones.sxy, &m.zones.preconsolidation,
                  &m.zones.specific_volume}) {
    v->assign(4 * nz, 0.0);
  }
  m.zones.model.assign(nz, ConstitutiveModel::elastic);
  m.zones.material.assign(nz, -1);
  m.zones.density.assign(nz, 0.0);
  m.zones.plastic.assign(nz, 0);
  m.zones.pore_pressure.assign(nz, 0.0);
  m.zones.pore_stiffness.assign(nz, 0.0);
  m.grid = std::move(grid);
  return m;
}

namespace {
void check_zones_and_density(const FdmModel& m, const std::vector<std::int32_t>& zones, double density) {
  if (!(density > 0.0) || !std::isfinite(density)) {
    throw std::invalid_argument("material: density must be finite and > 0");
  }
  for (std::int32_t z : zones) {
    if (z < 0 || z >= m.grid.zone_count()) {
      throw std::invalid_argument("material: zone id " + std::to_string(z) + " outside 0.." +
                                  std::to_string(m.grid.zone_count() - 1));
    }
  }
}
void point_zones(FdmModel& m, const std::vector<std::int32_t>& zones, ConstitutiveModel model, std::size_t material,
                 double density) {
  for (std::int32_t z : zones) {
    m.zones.model[z] = model;
    m.zones.material[z] = static_cast<std::int32_t>(material);
    m.zones.density[z] = density;
  }
  m.derived_stale = true;
  m.masses_stale = true;
}
}  // namespace

void assign_elastic(FdmModel& m, const std::vector<std::int32_t>& zones, const ElasticProperties& p, double density) {
  validate_elastic_properties(p);
  check_zones_and_density(m, zones, density);
  m.elastic_materials.push_back(p);
  point_zones(m, zones, ConstitutiveModel::elastic, m.elastic_materials.size() - 1, density);
}

void assign_mohr_coulomb(FdmModel& m, const std::vector<std::int32_t>& zones, const MohrCoulombProperties& p,
                         double density) {
  make_mohr_coulomb_constants(p);  // validates
  check_zones_and_density(m, zones, density);
  m.mohr_coulomb_materials.push_back(p);
  point_zones(m, zones, ConstitutiveModel::mohr_coulomb, m.mohr_coulomb_materials.size() - 1, density);
}

void assign_cam_clay(FdmModel& m, const std::vector<std::int32_t>& zones, const CamClayProperties& p,
                     double density) {
  validate_cam_clay_properties(p);
  check_zones_and_density(m, zones, density);
  m.cam_clay_materials.push_back(p);
  point_zones(m, zones, ConstitutiveModel::modified_cam_clay, m.cam_clay_materials.size() - 1, density);
}

void set_pore_fluid(FdmModel& m, const std::vector<std::int32_t>& zones, double pore_stiffness) {
  if (!(pore_stiffness >= 0.0) || !std::isfinite(pore_stiffness)) {
    throw std::invalid_argument("pore fluid: K_w / n must be finite and >= 0");
  }
  check_zones_and_density(m, zones, 1.0);
  for (std::int32_t z : zones) m.zones.pore_stiffness[z] = pore_stiffness;
  m.derived_stale = true;
  m.masses_stale = true;
}

std::vector<std::int32_t> all_zones(const FdmModel& m) {
  std::vector<std::int32_t> ids(static_cast<std::size_t>(m.grid.zone_count()));
  for (std::size_t z = 0; z < ids.size(); ++z) ids[z] = static_cast<std::int32_t>(z);
  return ids;
}

}  // namespace demfdm::fdm
