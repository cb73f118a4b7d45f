#pragma once
// The mock DEM side's "physics": each wall segment is backed by a Winkler bed of linear springs (stiffness
// k per unit length of wall, N/m per m) anchored at the segment's initial position. For a segment of length
// L whose end displacements are u_a, u_b (displacement linear along it), the springs exert on the wall
//   F = -k L (u_a + u_b) / 2,          M_mid = -k L^2 / 12 * (t x (u_b - u_a))
// (integrate -k u(s) and -k s t x u(s) over s in [-L/2, L/2]; t the unit tangent a -> b), and each node
// carries stiffness k L / 2 from each of its segments. Exact, simple, and it opposes motion: the sign check
// of the conformance kit holds for it as it must for a real DEM.
#include <cmath>
#include <cstdint>
#include <vector>

#include "demfdm/protocol/messages.hpp"

namespace demfdm::mocks {

struct SpringWalls {
  double k = 1.0e7;  // N/m per metre of wall
  std::vector<double> x0, y0, x, y;
  std::vector<std::uint32_t> a, b;
  std::vector<protocol::BoundaryKind> kind;

  void define(const protocol::InterfaceDefinition& d) {
    x0 = d.node_x;
    y0 = d.node_y;
    x = x0;
    y = y0;
    a = d.segment_a;
    b = d.segment_b;
    kind = d.segment_boundary;
  }

  void step(const protocol::CycleVelocities& in, bool want_stiffness, protocol::CycleForces& out) {
    if (in.has_positions) {
      x = in.x;
      y = in.y;
    }
    for (std::size_t i = 0; i < x.size(); ++i) {
      x[i] += in.vx[i] * in.time_step;
      y[i] += in.vy[i] * in.time_step;
    }
    const std::size_t s = a.size();
    out.fx.assign(s, 0.0);
    out.fy.assign(s, 0.0);
    out.moment.assign(s, 0.0);
    out.has_stiffness = want_stiffness;
    out.node_stiffness.assign(want_stiffness ? x.size() : 0, 0.0);
    out.summary = {};
    for (std::size_t j = 0; j < s; ++j) {
      const auto ia = a[j], ib = b[j];
      const double lx = x0[ib] - x0[ia], ly = y0[ib] - y0[ia];
      const double L = std::hypot(lx, ly);
      const double tx = lx / L, ty = ly / L;
      const double uax = x[ia] - x0[ia], uay = y[ia] - y0[ia];
      const double ubx = x[ib] - x0[ib], uby = y[ib] - y0[ib];
      out.fx[j] = -k * L * 0.5 * (uax + ubx);
      out.fy[j] = -k * L * 0.5 * (uay + uby);
      out.moment[j] = -k * L * L / 12.0 * (tx * (uby - uay) - ty * (ubx - uax));
      if (want_stiffness) {
        out.node_stiffness[ia] += 0.5 * k * L;
        out.node_stiffness[ib] += 0.5 * k * L;
      }
      if (kind[j] == protocol::BoundaryKind::kLoadingPlate) {
        out.summary.plate_reaction_x += out.fx[j];
        out.summary.plate_reaction_y += out.fy[j];
      }
    }
  }
};

}  // namespace demfdm::mocks
