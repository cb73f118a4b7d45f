#include "demfdm/dem/coupling_interface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace demfdm::dem {

namespace {
constexpr std::size_t kMaxInterfaceEntities = 262144;  // protocol limit (SPEC 2.1)
}

CouplingInterface::CouplingInterface(Model& model, const InterfaceGeometry& g, std::uint8_t wall_material,
                                     const std::string& name)
    : model_(model) {
  const std::size_t n = g.node_x.size(), s = g.segment_a.size();
  if (n == 0 || s == 0) throw std::invalid_argument("interface: needs at least one node and one segment");
  if (n > kMaxInterfaceEntities || s > kMaxInterfaceEntities) {
    throw std::invalid_argument(fmt::format("interface: {} nodes and {} segments exceed the limit {}", n, s,
                                            kMaxInterfaceEntities));
  }
  if (g.node_y.size() != n || (!g.node_id.empty() && g.node_id.size() != n)) {
    throw std::invalid_argument(fmt::format("interface: node arrays differ in length (x {}, y {}, id {})", n,
                                            g.node_y.size(), g.node_id.size()));
  }
  if (g.segment_b.size() != s || g.segment_boundary.size() != s) {
    throw std::invalid_argument(fmt::format("interface: segment arrays differ in length (a {}, b {}, kind {})", s,
                                            g.segment_b.size(), g.segment_boundary.size()));
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(g.node_x[k]) || !std::isfinite(g.node_y[k])) {
      throw std::invalid_argument(fmt::format("interface: node {} is not finite", k));
    }
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> segments;
  for (std::size_t k = 0; k < s; ++k) {
    const std::uint32_t a = g.segment_a[k], b = g.segment_b[k];
    if (a >= n || b >= n) {
      throw std::invalid_argument(fmt::format("interface: segment {} refers to node {} of {}", k, std::max(a, b), n));
    }
    if (std::hypot(g.node_x[a] - g.node_x[b], g.node_y[a] - g.node_y[b]) == 0.0) {
      throw std::invalid_argument(fmt::format("interface: segment {} has zero length", k));
    }
    if (static_cast<std::uint8_t>(g.segment_boundary[k]) > 5) {
      throw std::invalid_argument(fmt::format("interface: segment {} has unknown boundary kind {}", k,
                                              static_cast<int>(g.segment_boundary[k])));
    }
    segments.emplace_back(a, b);
  }
  group_ = model.add_wall(name, g.node_x, g.node_y, segments, wall_material);
  model.walls().groups[group_].motion = WallMotion::kExternal;
  node_count_ = n;
  boundary_ = g.segment_boundary;
}

CouplingInterface::CouplingInterface(Model& model, std::size_t existing_group,
                                     std::vector<InterfaceBoundary> segment_boundary)
    : model_(model), group_(existing_group), boundary_(std::move(segment_boundary)) {
  if (existing_group >= model.walls().groups.size()) {
    throw std::invalid_argument(fmt::format("interface: wall group {} does not exist", existing_group));
  }
  const WallGroup& g = model.walls().groups[existing_group];
  if (g.segments.size() != boundary_.size()) {
    throw std::invalid_argument(fmt::format("interface: group '{}' has {} segments, {} kinds given", g.name,
                                            g.segments.size(), boundary_.size()));
  }
  node_count_ = g.nodes.size();
}

void CouplingInterface::set_boundary_material(InterfaceBoundary kind, std::uint8_t material) {
  WallSystem& w = model_.walls();
  const WallGroup& g = w.groups[group_];
  for (std::size_t k = 0; k < boundary_.size(); ++k) {
    if (boundary_[k] == kind) w.material[g.segments[k]] = material;
  }
}

void CouplingInterface::set_node_velocities(std::span<const double> vx, std::span<const double> vy) {
  if (vx.size() != node_count_ || vy.size() != node_count_) {
    throw std::invalid_argument(fmt::format("interface: {} / {} velocities for {} nodes", vx.size(), vy.size(),
                                            node_count_));
  }
  WallSystem& w = model_.walls();
  const WallGroup& g = w.groups[group_];
  for (std::size_t k = 0; k < node_count_; ++k) {
    if (!std::isfinite(vx[k]) || !std::isfinite(vy[k])) {
      throw std::invalid_argument(fmt::format("interface: velocity of node {} is not finite", k));
    }
    w.nodes.vx[g.nodes[k]] = vx[k];
    w.nodes.vy[g.nodes[k]] = vy[k];
  }
}

void CouplingInterface::reset_node_positions(std::span<const double> x, std::span<const double> y) {
  if (x.size() != node_count_ || y.size() != node_count_) {
    throw std::invalid_argument(fmt::format("interface: {} / {} positions for {} nodes", x.size(), y.size(),
                                            node_count_));
  }
  WallSystem& w = model_.walls();
  const WallGroup& g = w.groups[group_];
  for (std::size_t k = 0; k < node_count_; ++k) {
    if (!std::isfinite(x[k]) || !std::isfinite(y[k])) {
      throw std::invalid_argument(fmt::format("interface: position of node {} is not finite", k));
    }
    w.nodes.x[g.nodes[k]] = x[k];
    w.nodes.y[g.nodes[k]] = y[k];
  }
  model_.invalidate_neighbours();
}

void CouplingInterface::step(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument(fmt::format("interface: time step {} must be > 0", dt));
  // Forces last (Model::cycle_forces_last): the loads read after this step are those of the walls at t + dt.
  model_.cycle_forces_last(dt);
}

void CouplingInterface::segment_loads(std::vector<double>& fx, std::vector<double>& fy,
                                      std::vector<double>& moment) const {
  const WallSystem& w = model_.walls();
  const WallGroup& g = w.groups[group_];
  fx.resize(g.segments.size());
  fy.resize(g.segments.size());
  moment.resize(g.segments.size());
  for (std::size_t k = 0; k < g.segments.size(); ++k) {
    fx[k] = w.force_x[g.segments[k]];
    fy[k] = w.force_y[g.segments[k]];
    moment[k] = w.moment[g.segments[k]];
  }
}

void CouplingInterface::node_stiffness(std::vector<double>& stiffness) const {
  const WallSystem& w = model_.walls();
  const WallGroup& g = w.groups[group_];
  stiffness.resize(node_count_);
  for (std::size_t k = 0; k < node_count_; ++k) stiffness[k] = w.node_stiffness[g.nodes[k]];
}

CouplingSummary CouplingInterface::summary(bool with_unbalanced_force_ratio) {
  CouplingSummary out;
  const WallSystem& w = model_.walls();
  const WallGroup& g = w.groups[group_];
  for (std::size_t k = 0; k < g.segments.size(); ++k) {
    if (boundary_[k] != InterfaceBoundary::kLoadingPlate) continue;
    out.plate_reaction_x += w.force_x[g.segments[k]];
    out.plate_reaction_y += w.force_y[g.segments[k]];
  }
  out.max_overlap_ratio = model_.last_cycle().max_overlap_ratio;
  out.kinetic_energy = model_.kinetic_energy();
  out.particle_count = static_cast<std::uint32_t>(model_.balls().size());
  out.contact_count = model_.last_cycle().ball_contacts + model_.last_cycle().wall_contacts;
  if (with_unbalanced_force_ratio) out.unbalanced_force_ratio = model_.unbalanced_force_ratio();
  return out;
}

void CouplingInterface::bounding_box(double& x_min, double& x_max, double& y_min, double& y_max) const {
  const WallSystem& w = model_.walls();
  const WallGroup& g = w.groups[group_];
  x_min = y_min = std::numeric_limits<double>::max();
  x_max = y_max = std::numeric_limits<double>::lowest();
  for (std::size_t k = 0; k < g.segments.size(); ++k) {
    if (boundary_[k] == InterfaceBoundary::kLoadingPlate) continue;  // the plate may overhang the bore
    for (std::uint32_t v : {w.node_a[g.segments[k]], w.node_b[g.segments[k]]}) {
      x_min = std::min(x_min, w.nodes.x[v]);
      x_max = std::max(x_max, w.nodes.x[v]);
      y_min = std::min(y_min, w.nodes.y[v]);
      y_max = std::max(y_max, w.nodes.y[v]);
    }
  }
}

}  // namespace demfdm::dem
