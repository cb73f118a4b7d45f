#include "demfdm/dem/wall_state.hpp"

#include <stdexcept>

namespace demfdm::dem {

void finalise_topology(WallSystem& walls) {
  const std::size_t n_nodes = walls.nodes.size();
  const std::size_t n_segments = walls.segment_count();
  walls.node_segment_start.assign(n_nodes + 1, 0);
  for (std::size_t s = 0; s < n_segments; ++s) {
    ++walls.node_segment_start[walls.node_a[s] + 1];
    ++walls.node_segment_start[walls.node_b[s] + 1];
  }
  for (std::size_t v = 0; v < n_nodes; ++v) walls.node_segment_start[v + 1] += walls.node_segment_start[v];
  walls.node_segment_list.assign(walls.node_segment_start[n_nodes], 0);
  std::vector<std::uint32_t> fill(walls.node_segment_start.begin(), walls.node_segment_start.end() - 1);
  for (std::size_t s = 0; s < n_segments; ++s) {
    walls.node_segment_list[fill[walls.node_a[s]]++] = static_cast<std::uint32_t>(s);
    walls.node_segment_list[fill[walls.node_b[s]]++] = static_cast<std::uint32_t>(s);
  }
  walls.force_x.assign(n_segments, 0.0);
  walls.force_y.assign(n_segments, 0.0);
  walls.moment.assign(n_segments, 0.0);
  walls.contact_count.assign(n_segments, 0);
  walls.stiffness_sum.assign(n_segments, 0.0);
  walls.node_stiffness.assign(n_nodes, 0.0);
}

std::size_t add_wall_group(WallSystem& walls, const std::string& name, const std::vector<double>& node_x,
                           const std::vector<double>& node_y,
                           const std::vector<std::pair<std::uint32_t, std::uint32_t>>& local_segments,
                           std::uint8_t material) {
  if (node_x.size() != node_y.size()) throw std::invalid_argument("wall group '" + name + "': x and y differ in length");
  WallGroup group;
  group.name = name;
  const auto base = static_cast<std::uint32_t>(walls.nodes.size());
  for (std::size_t k = 0; k < node_x.size(); ++k) {
    walls.nodes.x.push_back(node_x[k]);
    walls.nodes.y.push_back(node_y[k]);
    walls.nodes.vx.push_back(0.0);
    walls.nodes.vy.push_back(0.0);
    group.nodes.push_back(base + static_cast<std::uint32_t>(k));
  }
  const auto group_index = static_cast<std::uint32_t>(walls.groups.size());
  for (const auto& [a, b] : local_segments) {
    if (a >= node_x.size() || b >= node_x.size() || a == b) {
      throw std::invalid_argument("wall group '" + name + "': segment (" + std::to_string(a) + ", " +
                                  std::to_string(b) + ") must join two different nodes of " +
                                  std::to_string(node_x.size()));
    }
    group.segments.push_back(static_cast<std::uint32_t>(walls.node_a.size()));
    walls.node_a.push_back(base + a);
    walls.node_b.push_back(base + b);
    walls.material.push_back(material);
    walls.group.push_back(group_index);
  }
  walls.groups.push_back(group);
  finalise_topology(walls);
  return group_index;
}

void remove_wall_group(WallSystem& walls, std::size_t group_index) {
  if (group_index >= walls.groups.size()) throw std::out_of_range("remove_wall_group: no such group");
  const WallGroup removed = walls.groups[group_index];
  // Node and segment index maps (old -> new, or npos for removed).
  constexpr std::uint32_t kGone = 0xffffffffu;
  std::vector<std::uint32_t> node_map(walls.nodes.size(), 0);
  for (std::uint32_t v : removed.nodes) node_map[v] = kGone;
  WallNodes nodes;
  for (std::size_t v = 0; v < walls.nodes.size(); ++v) {
    if (node_map[v] == kGone) continue;
    node_map[v] = static_cast<std::uint32_t>(nodes.x.size());
    nodes.x.push_back(walls.nodes.x[v]);
    nodes.y.push_back(walls.nodes.y[v]);
    nodes.vx.push_back(walls.nodes.vx[v]);
    nodes.vy.push_back(walls.nodes.vy[v]);
  }
  std::vector<std::uint32_t> segment_map(walls.segment_count(), 0);
  std::vector<std::uint32_t> a, b, group;
  std::vector<std::uint8_t> material;
  for (std::size_t s = 0; s < walls.segment_count(); ++s) {
    if (walls.group[s] == group_index) {
      segment_map[s] = kGone;
      continue;
    }
    segment_map[s] = static_cast<std::uint32_t>(a.size());
    a.push_back(node_map[walls.node_a[s]]);
    b.push_back(node_map[walls.node_b[s]]);
    material.push_back(walls.material[s]);
    group.push_back(walls.group[s] > group_index ? walls.group[s] - 1 : walls.group[s]);
  }
  walls.groups.erase(walls.groups.begin() + static_cast<std::ptrdiff_t>(group_index));
  for (WallGroup& g : walls.groups) {
    for (auto& v : g.nodes) v = node_map[v];
    for (auto& s : g.segments) s = segment_map[s];
  }
  walls.nodes = std::move(nodes);
  walls.node_a = std::move(a);
  walls.node_b = std::move(b);
  walls.material = std::move(material);
  walls.group = std::move(group);
  finalise_topology(walls);
}

}  // namespace demfdm::dem
