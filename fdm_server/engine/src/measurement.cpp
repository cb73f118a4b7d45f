#include "demfdm/fdm/measurement.hpp"

#include <cmath>
#include <stdexcept>

#include "demfdm/fdm/triangle_kinematics.hpp"

namespace demfdm::fdm {

StressTensor zone_effective_stress(const FdmModel& m, std::int32_t z) {
  const std::int32_t* zn = &m.grid.zone_nodes[4 * static_cast<std::size_t>(z)];
  double x[4], y[4];
  for (int k = 0; k < 4; ++k) {
    x[k] = m.nodes.x[zn[k]];
    y[k] = m.nodes.y[zn[k]];
  }
  StressTensor s;
  double weight_sum = 0.0;
  for (int t = 0; t < 4; ++t) {
    const double w = triangle_gradients(x, y, kZoneTriangles[t]).twice_area;
    const std::size_t i = 4 * static_cast<std::size_t>(z) + t;
    s.xx += w * m.zones.sxx[i];
    s.yy += w * m.zones.syy[i];
    s.zz += w * m.zones.szz[i];
    s.xy += w * m.zones.sxy[i];
    weight_sum += w;
  }
  s.xx /= weight_sum;
  s.yy /= weight_sum;
  s.zz /= weight_sum;
  s.xy /= weight_sum;
  return s;
}

StressTensor zone_total_stress(const FdmModel& m, std::int32_t z) {
  StressTensor s = zone_effective_stress(m, z);
  const double pw = m.zones.pore_pressure[z];
  s.xx -= pw;
  s.yy -= pw;
  s.zz -= pw;
  return s;
}

StrainTensor zone_strain(const FdmModel& m, std::int32_t z) {
  const std::int32_t* zn = &m.grid.zone_nodes[4 * static_cast<std::size_t>(z)];
  double x[4], y[4], ux[4], uy[4];
  for (int k = 0; k < 4; ++k) {
    x[k] = m.grid.x[zn[k]];
    y[k] = m.grid.y[zn[k]];
    ux[k] = m.nodes.ux[zn[k]];
    uy[k] = m.nodes.uy[zn[k]];
  }
  StrainTensor e;
  double weight_sum = 0.0;
  for (int t = 0; t < 4; ++t) {
    const auto& tri = kZoneTriangles[t];
    const TriangleGradients g = triangle_gradients(x, y, tri);
    double dux_dx = 0.0, duy_dy = 0.0, dux_dy = 0.0, duy_dx = 0.0;
    for (int l = 0; l < 3; ++l) {
      dux_dx += ux[tri[l]] * g.b[l];
      duy_dy += uy[tri[l]] * g.c[l];
      dux_dy += ux[tri[l]] * g.c[l];
      duy_dx += uy[tri[l]] * g.b[l];
    }
    // Area weight 2A cancels the 1 / (2A) of the gradient.
    e.xx += dux_dx;
    e.yy += duy_dy;
    e.xy += 0.5 * (dux_dy + duy_dx);
    weight_sum += g.twice_area;
  }
  e.xx /= weight_sum;
  e.yy /= weight_sum;
  e.xy /= weight_sum;
  return e;
}

double mean_stress(const StressTensor& s) { return -(s.xx + s.yy + s.zz) / 3.0; }

double deviatoric_stress(const StressTensor& s) {
  const double p = -mean_stress(s);
  const double dx = s.xx - p, dy = s.yy - p, dz = s.zz - p;
  return std::sqrt(1.5 * (dx * dx + dy * dy + dz * dz + 2.0 * s.xy * s.xy));
}

void support_force(const FdmModel& m, const std::vector<std::int32_t>& nodes, double& fx, double& fy) {
  fx = 0.0;
  fy = 0.0;
  for (std::int32_t i : nodes) {
    if (m.nodes.fixity[i] & fixity::x) fx -= m.nodes.fx[i];
    if (m.nodes.fixity[i] & fixity::y) fy -= m.nodes.fy[i];
  }
}

HistoryRecorder::HistoryRecorder(std::int64_t interval) : interval_(interval) {
  if (interval < 1) throw std::invalid_argument("history interval must be >= 1 cycle");
}

void HistoryRecorder::add(std::string name, Probe probe) {
  if (!cycles_.empty()) throw std::logic_error("history: probes must be added before the first record");
  names_.push_back(std::move(name));
  probes_.push_back(std::move(probe));
}

void HistoryRecorder::maybe_record(const FdmModel& model) {
  if (model.cycle % interval_ == 0) record(model);
}

void HistoryRecorder::record(const FdmModel& model) {
  cycles_.push_back(model.cycle);
  for (const Probe& p : probes_) values_.push_back(p(model));
}

}  // namespace demfdm::fdm
