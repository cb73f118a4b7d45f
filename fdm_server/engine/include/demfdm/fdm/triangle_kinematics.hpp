#pragma once
#include <array>

namespace demfdm::fdm {

// FLAC's mixed discretization (Marti & Cundall 1982; Cundall & Board 1988; FLAC Theory, "Mixed
// Discretization"): each quadrilateral zone (nodes 0..3 counter-clockwise) is covered twice, by two overlays
// of two constant-strain triangles each. Overlay A cuts along diagonal 0-2, overlay B along 1-3.
// Triangles 0 and 1 form overlay A, triangles 2 and 3 overlay B; each triangle lists its nodes
// counter-clockwise as local zone node indices.
inline constexpr std::array<std::array<int, 3>, 4> kZoneTriangles{{{0, 1, 2}, {0, 2, 3}, {0, 1, 3}, {1, 2, 3}}};

// Twice the signed area of triangle (a, b, c); positive when counter-clockwise.
inline double twice_triangle_area(double xa, double ya, double xb, double yb, double xc, double yc) {
  return (xb - xa) * (yc - ya) - (xc - xa) * (yb - ya);
}

// Edge normals of a triangle: for node k of (i, j, k) the gradient of its linear shape function is
// (b_k, c_k) / (2 A) with b_i = y_j - y_k, c_i = x_k - x_j (cyclic). By Gauss' theorem this is the same as
// FLAC's contour integral of the velocity along the triangle edges.
struct TriangleGradients {
  double b[3];
  double c[3];
  double twice_area;
};

inline TriangleGradients triangle_gradients(const double* x, const double* y, const std::array<int, 3>& t) {
  const double x0 = x[t[0]], x1 = x[t[1]], x2 = x[t[2]];
  const double y0 = y[t[0]], y1 = y[t[1]], y2 = y[t[2]];
  TriangleGradients g;
  g.b[0] = y1 - y2;
  g.b[1] = y2 - y0;
  g.b[2] = y0 - y1;
  g.c[0] = x2 - x1;
  g.c[1] = x0 - x2;
  g.c[2] = x1 - x0;
  g.twice_area = g.c[2] * g.b[1] - g.c[1] * g.b[2];  // (x1-x0)(y2-y0) - (x2-x0)(y1-y0)
  return g;
}

}  // namespace demfdm::fdm
