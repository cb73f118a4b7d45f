#include "demfdm/fdm/initial_stress.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "demfdm/fdm/triangle_kinematics.hpp"

namespace demfdm::fdm {

namespace {
void check_zone(const FdmModel& m, std::int32_t z) {
  if (z < 0 || z >= m.grid.zone_count()) {
    throw std::invalid_argument("zone id " + std::to_string(z) + " outside 0.." + std::to_string(m.grid.zone_count() - 1));
  }
}
}  // namespace

void set_zone_stress(FdmModel& m, const std::vector<std::int32_t>& zones, double sxx, double syy, double szz,
                     double sxy) {
  for (std::int32_t z : zones) {
    check_zone(m, z);
    for (int t = 0; t < 4; ++t) {
      const std::size_t s = 4 * static_cast<std::size_t>(z) + t;
      m.zones.sxx[s] = sxx;
      m.zones.syy[s] = syy;
      m.zones.szz[s] = szz;
      m.zones.sxy[s] = sxy;
    }
  }
  m.masses_stale = true;
}

void set_gravity_stress(FdmModel& m, const std::vector<std::int32_t>& zones, double surface_y, double surcharge,
                        double k0) {
  if (m.settings.gravity_x != 0.0 || !(m.settings.gravity_y <= 0.0)) {
    throw std::invalid_argument("gravity stress: gravity must point in -y");
  }
  if (!(k0 >= 0.0) || !std::isfinite(k0)) throw std::invalid_argument("gravity stress: K0 must be >= 0");
  const double g = -m.settings.gravity_y;
  for (std::int32_t z : zones) {
    check_zone(m, z);
    const std::int32_t* zn = &m.grid.zone_nodes[4 * static_cast<std::size_t>(z)];
    // Each sub-triangle gets the stress at its own centroid depth, so the discrete equilibrium of a uniform
    // column under gravity holds triangle by triangle.
    for (int t = 0; t < 4; ++t) {
      const auto& tri = kZoneTriangles[t];
      const double yc = (m.nodes.y[zn[tri[0]]] + m.nodes.y[zn[tri[1]]] + m.nodes.y[zn[tri[2]]]) / 3.0;
      const double syy = -(surcharge + m.zones.density[z] * g * (surface_y - yc));
      const std::size_t s = 4 * static_cast<std::size_t>(z) + t;
      m.zones.syy[s] = syy;
      m.zones.sxx[s] = k0 * syy;
      m.zones.szz[s] = k0 * syy;
      m.zones.sxy[s] = 0.0;
    }
  }
  m.masses_stale = true;
}

void set_cam_clay_state(FdmModel& m, const std::vector<std::int32_t>& zones, double ocr, double nc_line_volume,
                        double initial_void_ratio) {
  if (!(ocr >= 1.0) || !std::isfinite(ocr)) throw std::invalid_argument("cam clay state: OCR must be >= 1");
  for (std::int32_t z : zones) {
    check_zone(m, z);
    if (m.zones.model[z] != ConstitutiveModel::modified_cam_clay) {
      throw std::invalid_argument("cam clay state: zone " + std::to_string(z) + " is not a Cam clay zone");
    }
    const CamClayProperties& p = m.cam_clay_materials[m.zones.material[z]];
    for (int t = 0; t < 4; ++t) {
      const std::size_t s = 4 * static_cast<std::size_t>(z) + t;
      const double sxx = m.zones.sxx[s], syy = m.zones.syy[s], szz = m.zones.szz[s], sxy = m.zones.sxy[s];
      const double mean = -(sxx + syy + szz) / 3.0;
      if (!(mean > 0.0)) {
        throw std::invalid_argument("cam clay state: zone " + std::to_string(z) +
                                    " has mean effective stress <= 0; set the initial stress first");
      }
      const double dx = sxx + mean, dy = syy + mean, dz = szz + mean;
      const double q2 = 1.5 * (dx * dx + dy * dy + dz * dz + 2.0 * sxy * sxy);
      const double m2 = p.critical_state_ratio * p.critical_state_ratio;
      const double pc = ocr * (mean + q2 / (m2 * mean));
      m.zones.preconsolidation[s] = pc;
      if (nc_line_volume > 0.0) {
        // Wood (1990) ch. 4: NCL v = N - lambda ln(p_c / 1 kPa), unloading along kappa to p'.
        m.zones.specific_volume[s] = nc_line_volume - p.lambda * std::log(pc / 1000.0) + p.kappa * std::log(pc / mean);
      } else {
        if (!(initial_void_ratio > 0.0)) throw std::invalid_argument("cam clay state: void ratio must be > 0");
        m.zones.specific_volume[s] = 1.0 + initial_void_ratio;
      }
    }
  }
  m.masses_stale = true;
}

}  // namespace demfdm::fdm
