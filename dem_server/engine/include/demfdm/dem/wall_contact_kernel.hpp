#pragma once
#include <cstdint>
#include <vector>

#include "demfdm/dem/ball_contact_kernel.hpp"
#include "demfdm/dem/wall_state.hpp"

namespace demfdm::dem {

// A wall feature a ball touches this cycle, with the history it inherits, before its force is computed.
struct WallFeatureContact {
  std::uint32_t ball;     // ball index
  std::uint32_t feature;  // 2 s (edge) or 2 v + 1 (vertex)
  double px, py;          // contact point on the wall
  double t;               // position along the segment (edges)
  double distance;        // centre to contact point
  double shear_force, rolling_moment;  // from the previous cycle's contact with this or an adjacent feature
};

// Working space of wall_contact_forces, kept between cycles (its contents mean nothing between calls).
struct WallContactScratch {
  std::vector<WallFeatureContact> touching;  // this cycle's contacts, in ball order
  std::vector<char> previous_used;           // per previous contact: its history has been handed on
  std::vector<std::uint32_t> vertices_seen;  // the current ball's wall nodes already tested
};

// Ball–wall contacts with closest-feature logic over the connected segment chain, so a ball crossing a joint
// feels no force jump and keeps its shear history:
//  - edge contact with segment s when the ball centre projects strictly inside s (0 < t < 1);
//  - vertex contact with node v when the centre projects outside every candidate segment incident to v at v
//    (the vertex's own Voronoi region; otherwise an adjacent edge shadows it); one contact per node per ball;
//  - history passes from the previous cycle's contact with the same feature, else with an adjacent feature
//    (edge <-> its nodes, edge <-> edge sharing a node).
// Accumulates on each segment the force the balls exert and its moment about the segment midpoint; an edge
// contact goes to its segment only, a vertex contact is split evenly over the node's segments.
// `previous` holds the previous cycle's contacts (ball indices of the current order), `contacts` receives this
// cycle's; `scratch` is working space kept by the caller between cycles so that no cycle allocates. The contact
// law is contact_law.hpp's, dispatched once per call to the instantiation for `features`.
void wall_contact_forces(BallState& balls, WallSystem& walls, const NeighbourList& list,
                         const std::vector<PairParameters>& wall_parameters, const WallContactList& previous,
                         WallContactList& contacts, WallContactScratch& scratch, double dt,
                         const ContactFeatures& features, ContactPassResult& result);

}  // namespace demfdm::dem
