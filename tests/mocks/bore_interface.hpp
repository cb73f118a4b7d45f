#pragma once
// The interface the mock FDM side and the conformance kit (playing FDM) send: the half bore of a column,
// x in [0, b], y in [0, h], walked counter-clockwise so the particles lie on the left of every segment
// (SPEC.md 5.4): rigid base, column side (n_side segments), loading plate (own two nodes), symmetry axis.
#include <cstdint>

#include "demfdm/protocol/messages.hpp"

namespace demfdm::mocks {

struct BoreInterface {
  protocol::InterfaceDefinition definition;
  std::vector<std::uint32_t> side_nodes;   // indices of the column-side nodes, bottom to top
  std::vector<std::uint32_t> side_segments;
  std::uint32_t plate_segment = 0;
  std::vector<std::uint32_t> plate_nodes;  // the plate's two nodes
};

inline BoreInterface make_bore_interface(double b, double h, std::uint32_t n_side, double time_step) {
  using protocol::BoundaryKind;
  BoreInterface bi;
  auto& d = bi.definition;
  d.thickness = 1.0;
  d.time_step = time_step;
  auto add_node = [&](double x, double y) {
    d.node_id.push_back(static_cast<std::uint32_t>(1000 + d.node_id.size()));
    d.node_x.push_back(x);
    d.node_y.push_back(y);
    return static_cast<std::uint32_t>(d.node_id.size() - 1);
  };
  auto add_segment = [&](std::uint32_t a, std::uint32_t c, BoundaryKind k) {
    d.segment_a.push_back(a);
    d.segment_b.push_back(c);
    d.segment_boundary.push_back(k);
    return static_cast<std::uint32_t>(d.segment_a.size() - 1);
  };
  const auto origin = add_node(0.0, 0.0);
  for (std::uint32_t i = 0; i <= n_side; ++i) bi.side_nodes.push_back(add_node(b, h * i / n_side));
  const auto plate_right = add_node(b, h);
  const auto plate_left = add_node(0.0, h);
  bi.plate_nodes = {plate_right, plate_left};
  add_segment(origin, bi.side_nodes.front(), BoundaryKind::kRigidBase);
  for (std::uint32_t i = 0; i < n_side; ++i) {
    bi.side_segments.push_back(add_segment(bi.side_nodes[i], bi.side_nodes[i + 1], BoundaryKind::kColumnSide));
  }
  bi.plate_segment = add_segment(plate_right, plate_left, BoundaryKind::kLoadingPlate);
  add_segment(plate_left, origin, BoundaryKind::kSymmetryAxis);
  return bi;
}

}  // namespace demfdm::mocks
