#pragma once

#include <cstddef>
#include <vector>

namespace demfdm::fdm_coupled {

// The column's bulging measured on a physical length, not node by node.
//
// Why: the column side of the clay is loaded by a few force chains per zone edge (the plane-strain column is only
// ~5 grains wide), and the clay next to it is at its plastic limit, so the node-by-node lateral displacement is
// rough at grain scale: node values scatter by as much as their mean, and refining the grid changes them (a
// perfectly plastic boundary under point loads has no length scale of its own). Averaged over a depth window of a
// few column widths the profile is grid-independent (32 and 64 zones along the column agree to ~0.1 mm at 30 mm
// settlement with a 50 mm window, against ~0.5 mm node to node), and that is the profile a laboratory measures
// (the deformed column's outline, exhumed or X-rayed, is read at a few-millimetre resolution over the column's
// diameter-scale bulge: Sivakumar et al. 2004, Black et al. 2007).
//
// The side is the polyline (x_i, y_i), ordered or not; u(y) = x(y) - b is taken as piecewise linear between
// nodes, and its window mean is the exact integral of that polyline over [y - w/2, y + w/2] (clipped to the
// side's extent) divided by the clipped length. window = 0 returns the node values.
struct BulgingProfile {
  std::vector<double> depth;         // m below the side's top node, increasing
  std::vector<double> displacement;  // m: window-averaged x - b at that depth
};
BulgingProfile window_averaged_bulging(const std::vector<double>& x, const std::vector<double>& y,
                                       double column_half_width, double window);

// The summary's three bulging numbers from a window-averaged profile: the largest outward displacement, its
// depth, and the depth down to which the bulge stays above half its largest value. All zero when the side has not
// moved outward.
struct BulgingSummary {
  double max_bulging = 0.0;
  double depth_of_max_bulging = 0.0;
  double bulging_depth = 0.0;
};
BulgingSummary summarize_bulging(const BulgingProfile& profile);

// How rough the column side is at node scale (issue 11 item 6): the RMS of the second difference of the node
// values u_i = x_i - b down the side, u_{i-1} - 2 u_i + u_{i+1} (nodes ordered by height), over the side's mean
// u. A smooth bulge of a few column widths has second differences of order (zone / bulge length)^2 of its size,
// so well under 0.1 of its mean; a zig-zag node by node has them of the order of the bulge itself. NaN with
// fewer than three nodes or a mean bulge <= 0 (the side has not moved outward).
double bulging_roughness(const std::vector<double>& x, const std::vector<double>& y, double column_half_width);

}  // namespace demfdm::fdm_coupled
