#include "demfdm/fdm_coupled/interface_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "demfdm/fdm/segment_load.hpp"
#include "demfdm/fdm_coupled/state_stream.hpp"

namespace demfdm::fdm_coupled {

using protocol::BoundaryKind;

InterfaceMap::InterfaceMap(const fdm::UnitCellMesh& mesh, const UnitCellDimensions& cell) {
  const auto& grid = mesh.grid;
  auto& d = definition_;
  d.thickness = cell.thickness;
  d.time_step = 1.0;
  auto add = [&](ProtocolNode n, std::uint32_t id) {
    nodes_.push_back(n);
    d.node_id.push_back(id);
    d.node_x.push_back(n.grid_node >= 0 ? grid.x[n.grid_node] : n.x);
    d.node_y.push_back(n.grid_node >= 0 ? grid.y[n.grid_node] : n.y);
    return nodes_.size() - 1;
  };
  auto segment = [&](std::size_t a, std::size_t b, BoundaryKind k) {
    d.segment_a.push_back(static_cast<std::uint32_t>(a));
    d.segment_b.push_back(static_cast<std::uint32_t>(b));
    d.segment_boundary.push_back(k);
    return d.segment_a.size() - 1;
  };
  // mesh.interface_nodes runs from the top of the side down (and along the base to the axis): reverse it.
  std::vector<std::int32_t> chain(mesh.interface_nodes.rbegin(), mesh.interface_nodes.rend());
  for (auto g : chain) add({g, 0, 0, false}, static_cast<std::uint32_t>(g));
  const double b = cell.plane_strain.column_half_width;
  const double h = cell.height;
  for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
    const bool on_side = std::abs(grid.x[chain[k]] - b) < 1e-12 * (1 + b) &&
                         std::abs(grid.x[chain[k + 1]] - b) < 1e-12 * (1 + b);
    grid_segments_.push_back(segment(k, k + 1, on_side ? BoundaryKind::kColumnSide : BoundaryKind::kColumnBase));
    if (on_side) {
      if (side_nodes_.empty() || side_nodes_.back() != k) side_nodes_.push_back(k);
      side_nodes_.push_back(k + 1);
    }
  }
  const auto virtual_id = [&](std::uint32_t k) { return static_cast<std::uint32_t>(grid.node_count()) + k; };
  const auto plate_right = add({-1, b, h, true}, virtual_id(0));
  const auto plate_left = add({-1, 0.0, h, true}, virtual_id(1));
  plate_segment_ = segment(plate_right, plate_left, BoundaryKind::kLoadingPlate);
  if (cell.end_bearing()) {
    const auto corner = add({-1, 0.0, 0.0, false}, virtual_id(2));
    segment(plate_left, corner, BoundaryKind::kSymmetryAxis);
    segment(corner, 0, BoundaryKind::kRigidBase);
  } else {
    segment(plate_left, 0, BoundaryKind::kSymmetryAxis);
  }
  // Every grid node of the chain receives loads.
  load_nodes_.assign(chain.begin(), chain.end());
}

void InterfaceMap::positions(const fdm::FdmModel& m, std::vector<double>& x, std::vector<double>& y) const {
  const std::size_t n = nodes_.size();
  x.resize(n);
  y.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = nodes_[i];
    x[i] = p.grid_node >= 0 ? m.nodes.x[p.grid_node] : p.x;
    y[i] = p.grid_node >= 0 ? m.nodes.y[p.grid_node] : p.y;
  }
}

void InterfaceMap::velocities_and_move(const fdm::FdmModel& m, double plate_velocity, double dt,
                                       std::vector<double>& vx, std::vector<double>& vy) {
  const std::size_t n = nodes_.size();
  vx.resize(n);
  vy.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    auto& p = nodes_[i];
    if (p.grid_node >= 0) {
      vx[i] = m.nodes.vx[p.grid_node];
      vy[i] = m.nodes.vy[p.grid_node];
    } else {
      vx[i] = 0.0;
      vy[i] = p.on_plate ? -plate_velocity : 0.0;
      p.y += vy[i] * dt;
    }
  }
}

double InterfaceMap::plate_stiffness(const protocol::CycleForces& f) const {
  if (!f.has_stiffness || f.node_stiffness.size() != nodes_.size()) return 0.0;
  double k = 0.0;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    if (nodes_[i].on_plate) k += f.node_stiffness[i];
  }
  return k;
}

void InterfaceMap::split_loads(const fdm::FdmModel& m, const protocol::CycleForces& f, double stiffness_factor,
                               NodalLoads& loads) const {
  auto& fx = loads.fx;
  auto& fy = loads.fy;
  fx.assign(load_nodes_.size(), 0.0);
  fy.assign(load_nodes_.size(), 0.0);
  for (auto j : grid_segments_) {
    const auto a = definition_.segment_a[j], b = definition_.segment_b[j];
    const auto ga = nodes_[a].grid_node, gb = nodes_[b].grid_node;
    const auto pair = fdm::split_segment_load(m.nodes.x[ga], m.nodes.y[ga], m.nodes.x[gb], m.nodes.y[gb], f.fx[j],
                                              f.fy[j], f.moment[j]);
    fx[a] += pair.ax;
    fy[a] += pair.ay;
    fx[b] += pair.bx;
    fy[b] += pair.by;
  }
  // The coupling forces are per metre out of plane in the FDM; the DEM's loads are over its thickness t.
  const double per_metre = 1.0 / definition_.thickness;
  for (std::size_t i = 0; i < fx.size(); ++i) {
    fx[i] *= per_metre;
    fy[i] *= per_metre;
  }
  loads.stiffness_nodes.clear();
  loads.stiffness_values.clear();
  if (f.has_stiffness) {
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      if (nodes_[i].grid_node < 0) continue;
      loads.stiffness_nodes.push_back(nodes_[i].grid_node);
      loads.stiffness_values.push_back(stiffness_factor * f.node_stiffness[i] * per_metre);
    }
  }
}

std::vector<double> InterfaceMap::side_x(const fdm::FdmModel& m) const {
  std::vector<double> x;
  for (auto i : side_nodes_) x.push_back(m.nodes.x[nodes_[i].grid_node]);
  return x;
}

std::vector<double> InterfaceMap::side_y(const fdm::FdmModel& m) const {
  std::vector<double> y;
  for (auto i : side_nodes_) y.push_back(m.nodes.y[nodes_[i].grid_node]);
  return y;
}

void InterfaceMap::save_positions(std::ostream& o) const {
  put<std::uint64_t>(o, nodes_.size());
  for (const auto& p : nodes_) {
    put(o, p.x);
    put(o, p.y);
  }
}

void InterfaceMap::load_positions(std::istream& i) {
  const auto n = get<std::uint64_t>(i);
  if (n != nodes_.size()) {
    throw std::runtime_error("coupled FDM checkpoint belongs to another interface (node counts differ)");
  }
  for (auto& p : nodes_) {
    p.x = get<double>(i);
    p.y = get<double>(i);
  }
}

}  // namespace demfdm::fdm_coupled
