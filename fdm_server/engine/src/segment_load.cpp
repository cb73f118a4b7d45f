#include "demfdm/fdm/segment_load.hpp"

#include <cmath>
#include <stdexcept>

namespace demfdm::fdm {

NodalForcePair split_segment_load(double xa, double ya, double xb, double yb, double fx, double fy, double moment) {
  const double dx = xb - xa;
  const double dy = yb - ya;
  const double length = std::sqrt(dx * dx + dy * dy);
  if (!(length > 0.0) || !std::isfinite(length)) {
    throw std::invalid_argument("split_segment_load: segment has zero or non-finite length");
  }
  const double tx = dx / length;
  const double ty = dy / length;
  const double nx = -ty;  // n = z x t
  const double ny = tx;
  const double m_over_l = moment / length;
  return {0.5 * fx - m_over_l * nx, 0.5 * fy - m_over_l * ny, 0.5 * fx + m_over_l * nx, 0.5 * fy + m_over_l * ny};
}

}  // namespace demfdm::fdm
