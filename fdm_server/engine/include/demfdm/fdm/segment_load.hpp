#pragma once

namespace demfdm::fdm {

// Two nodal forces at the ends A, B of a boundary segment that carry a resultant (Fx, Fy) and a moment M
// about the segment midpoint (counter-clockwise positive), as the DEM reports a wall segment's load.
// With L = |B - A|, unit tangent t = (B - A) / L and n = z x t = (-t_y, t_x):
//     F_A = F / 2 - (M / L) n,   F_B = F / 2 + (M / L) n.
// Derivation: F_A + F_B = F; the moment about the midpoint is (L/2) t x (F_B - F_A) = (L/2) t x (2 M / L) n
// = M (t x n) = M since t x n = t_x^2 + t_y^2 = 1. Throws std::invalid_argument for a zero-length segment.
struct NodalForcePair {
  double ax = 0.0, ay = 0.0;  // force on node A (N/m)
  double bx = 0.0, by = 0.0;  // force on node B (N/m)
};
NodalForcePair split_segment_load(double xa, double ya, double xb, double yb, double fx, double fy, double moment);

}  // namespace demfdm::fdm
