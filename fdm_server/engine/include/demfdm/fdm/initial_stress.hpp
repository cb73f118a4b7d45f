#pragma once
#include <cstdint>
#include <vector>

#include "demfdm/fdm/model.hpp"

namespace demfdm::fdm {

// Sets the (effective) stress of the zones' four sub-triangles (Pa, tension positive).
void set_zone_stress(FdmModel& model, const std::vector<std::int32_t>& zones, double sxx, double syy, double szz,
                     double sxy);

// Geostatic stress for gravity g = |settings.gravity_y| (gravity must point in -y): at a zone centroid depth
// d = surface_y - y_c, sigma_yy = -(surcharge + rho g d) with the zone's own density (exact for one density,
// layered grids need layer-wise calls), sigma_xx = sigma_zz = k0 sigma_yy, sigma_xy = 0. Pore pressure is
// excess pore pressure (zero initially), so these are effective stresses.
void set_gravity_stress(FdmModel& model, const std::vector<std::int32_t>& zones, double surface_y, double surcharge,
                        double k0);

// Cam clay state of the zones from their current stress: p_c = OCR * (p' + q^2 / (M^2 p')) (the yield
// surface through the stress, enlarged by the overconsolidation ratio), and the specific volume either from
// the normal compression line (Wood 1990, ch. 4: v = N - lambda ln p_c + kappa ln(p_c / p'), with N the
// specific volume at p' = 1 kPa, p in kPa) when nc_line_volume > 0, else v = 1 + initial_void_ratio.
void set_cam_clay_state(FdmModel& model, const std::vector<std::int32_t>& zones, double overconsolidation_ratio,
                        double nc_line_volume, double initial_void_ratio);

}  // namespace demfdm::fdm
