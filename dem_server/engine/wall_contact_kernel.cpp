#include "demfdm/dem/wall_contact_kernel.hpp"

#include <algorithm>
#include <cmath>

namespace demfdm::dem {

namespace {

struct FeatureContact {
  std::uint32_t feature;   // 2 s (edge) or 2 v + 1 (vertex)
  double px, py;           // contact point on the wall
  double t;                // position along the segment (edges)
  double distance;         // centre to contact point
};

bool features_adjacent(const WallSystem& walls, std::uint32_t f, std::uint32_t g) {
  if (f == g) return true;
  const bool f_edge = (f & 1u) == 0, g_edge = (g & 1u) == 0;
  if (!f_edge && !g_edge) return false;
  if (f_edge && g_edge) {
    const std::uint32_t s = f >> 1, r = g >> 1;
    return walls.node_a[s] == walls.node_a[r] || walls.node_a[s] == walls.node_b[r] ||
           walls.node_b[s] == walls.node_a[r] || walls.node_b[s] == walls.node_b[r];
  }
  const std::uint32_t s = f_edge ? (f >> 1) : (g >> 1);
  const std::uint32_t v = f_edge ? (g >> 1) : (f >> 1);
  return walls.node_a[s] == v || walls.node_b[s] == v;
}

// Projection parameter of point (px, py) on segment s (unclamped).
double projection(const WallSystem& walls, std::uint32_t s, double px, double py) {
  const WallNodes& nd = walls.nodes;
  const double ax = nd.x[walls.node_a[s]], ay = nd.y[walls.node_a[s]];
  const double ex = nd.x[walls.node_b[s]] - ax, ey = nd.y[walls.node_b[s]] - ay;
  const double len2 = ex * ex + ey * ey;
  return len2 > 0.0 ? ((px - ax) * ex + (py - ay) * ey) / len2 : 0.0;
}

}  // namespace

void wall_contact_forces(BallState& balls, WallSystem& walls, const NeighbourList& list,
                         const std::vector<PairParameters>& wall_parameters, const WallContactList& previous,
                         WallContactList& contacts, double dt, const ContactFeatures& features, ContactPassResult& result) {
  std::fill(walls.force_x.begin(), walls.force_x.end(), 0.0);
  std::fill(walls.force_y.begin(), walls.force_y.end(), 0.0);
  std::fill(walls.moment.begin(), walls.moment.end(), 0.0);
  std::fill(walls.contact_count.begin(), walls.contact_count.end(), 0u);
  std::fill(walls.stiffness_sum.begin(), walls.stiffness_sum.end(), 0.0);
  std::fill(walls.node_stiffness.begin(), walls.node_stiffness.end(), 0.0);

  contacts.clear();
  std::vector<char> previous_used(previous.size(), 0);
  std::size_t prev_cursor = 0;

  const WallNodes& nd = walls.nodes;
  const std::size_t candidate_count = list.wall_ball.size();
  std::vector<FeatureContact> found;
  std::vector<std::uint32_t> vertices_seen;

  std::size_t k = 0;
  while (k < candidate_count) {
    const std::uint32_t b = list.wall_ball[k];
    std::size_t k_end = k;
    while (k_end < candidate_count && list.wall_ball[k_end] == b) ++k_end;
    const double cx = balls.x[b], cy = balls.y[b], r = balls.radius[b];

    found.clear();
    vertices_seen.clear();
    for (std::size_t c = k; c < k_end; ++c) {
      const std::uint32_t s = list.wall_segment[c];
      const double t = projection(walls, s, cx, cy);
      if (t > 0.0 && t < 1.0) {
        const std::uint32_t a = walls.node_a[s], e = walls.node_b[s];
        const double px = nd.x[a] + t * (nd.x[e] - nd.x[a]);
        const double py = nd.y[a] + t * (nd.y[e] - nd.y[a]);
        const double dist = std::hypot(cx - px, cy - py);
        if (dist < r) found.push_back({2u * s, px, py, t, dist});
        continue;
      }
      const std::uint32_t v = (t <= 0.0) ? walls.node_a[s] : walls.node_b[s];
      if (std::find(vertices_seen.begin(), vertices_seen.end(), v) != vertices_seen.end()) continue;
      vertices_seen.push_back(v);
      const double dist = std::hypot(cx - nd.x[v], cy - nd.y[v]);
      if (dist >= r) continue;
      // Shadowed if the centre projects inside any segment meeting at v: that edge is at least as close.
      bool shadowed = false;
      for (std::uint32_t q = walls.node_segment_start[v]; q < walls.node_segment_start[v + 1]; ++q) {
        const double tq = projection(walls, walls.node_segment_list[q], cx, cy);
        if (tq > 0.0 && tq < 1.0) {
          shadowed = true;
          break;
        }
      }
      if (!shadowed) found.push_back({2u * v + 1u, nd.x[v], nd.y[v], 0.0, dist});
    }

    // Previous contacts of this ball (both lists are ordered by ball).
    while (prev_cursor < previous.size() && previous.ball[prev_cursor] < b) ++prev_cursor;
    std::size_t prev_end = prev_cursor;
    while (prev_end < previous.size() && previous.ball[prev_end] == b) ++prev_end;

    for (const FeatureContact& fc : found) {
      const bool is_edge = (fc.feature & 1u) == 0;
      const std::uint32_t s_or_v = fc.feature >> 1;
      const std::uint8_t mat = is_edge ? walls.material[s_or_v]
                                       : walls.material[walls.node_segment_list[walls.node_segment_start[s_or_v]]];
      const PairParameters& pp = wall_parameters[mat];
      // History: same feature first, else an adjacent one (the contact slid over a joint).
      double shear = 0.0, rolling = 0.0;
      std::size_t match = prev_end;
      for (std::size_t q = prev_cursor; q < prev_end; ++q) {
        if (!previous_used[q] && previous.feature[q] == fc.feature) { match = q; break; }
      }
      if (match == prev_end) {
        for (std::size_t q = prev_cursor; q < prev_end; ++q) {
          if (!previous_used[q] && features_adjacent(walls, previous.feature[q], fc.feature)) { match = q; break; }
        }
      }
      if (match != prev_end) {
        previous_used[match] = 1;
        shear = previous.shear_force[match];
        rolling = previous.rolling_moment[match];
      }

      const double nx = (cx - fc.px) / fc.distance, ny = (cy - fc.py) / fc.distance;  // wall -> ball
      const double overlap = r - fc.distance;
      const double ratio = overlap / r;
      if (ratio > result.worst_overlap_ratio) {
        result.worst_overlap_ratio = ratio;
        result.worst_first = b;
        result.worst_second = fc.feature;
      }
      // Wall velocity at the contact point: linear in position along a segment (exact for rigid motion).
      double wvx, wvy;
      if (is_edge) {
        const std::uint32_t a = walls.node_a[s_or_v], e = walls.node_b[s_or_v];
        wvx = (1.0 - fc.t) * nd.vx[a] + fc.t * nd.vx[e];
        wvy = (1.0 - fc.t) * nd.vy[a] + fc.t * nd.vy[e];
      } else {
        wvx = nd.vx[s_or_v];
        wvy = nd.vy[s_or_v];
      }
      const double dvx = balls.vx[b] - wvx, dvy = balls.vy[b] - wvy;
      const double fn_elastic = pp.kn * overlap;
      double fn = fn_elastic;
      const double mstar = balls.mass[b];
      if (features.viscous) {
        const double vn = dvx * nx + dvy * ny;
        const double cn = 2.0 * pp.beta_n * std::sqrt(pp.kn * mstar) + pp.gamma_n * mstar;
        fn -= cn * vn;
        if (features.energy) result.viscous_dissipation += cn * vn * vn * dt;
      }
      double force_x = fn * nx, force_y = fn * ny;  // on the ball
      double ft = 0.0;
      const double lever = fc.distance;  // centre to the wall contact point
      if (features.shear) {
        double vt = -dvx * ny + dvy * nx;
        if (features.rotation) vt -= balls.omega[b] * lever;
        const double trial = shear - pp.ks * vt * dt;
        const double limit = pp.friction * fn_elastic;
        double fs = trial;
        bool sliding = false;
        if (std::fabs(trial) > limit) {
          fs = std::copysign(limit, trial);
          sliding = true;
          if (features.energy) result.friction_dissipation += 0.5 * (shear + fs) * (trial - fs) / pp.ks;
        }
        shear = fs;
        ft = fs;
        if (features.viscous && !sliding) {
          const double cs = 2.0 * pp.beta_s * std::sqrt(pp.ks * mstar);
          ft -= cs * vt;
          if (features.energy) result.viscous_dissipation += cs * vt * vt * dt;
        }
        force_x -= ft * ny;
        force_y += ft * nx;
      } else {
        shear = 0.0;
      }
      double ball_moment = features.rotation ? -lever * ft : 0.0;
      if (features.rolling && features.rotation) {
        const double kr = pp.ks * r * r;
        const double trial = rolling - kr * balls.omega[b] * dt;
        const double limit = pp.rolling_friction * r * fn_elastic;
        double mr = trial;
        if (std::fabs(trial) > limit) {
          mr = std::copysign(limit, trial);
          if (features.energy && kr > 0.0) result.friction_dissipation += 0.5 * (rolling + mr) * (trial - mr) / kr;
        }
        rolling = mr;
        ball_moment += mr;
      } else {
        rolling = 0.0;
      }
      balls.fx[b] += force_x;
      balls.fy[b] += force_y;
      balls.moment[b] += ball_moment;
      if (features.energy) result.wall_work += (force_x * wvx + force_y * wvy) * dt;
      ++result.contact_count;
      if (ratio > 0.0) result.normal_force_sum += std::hypot(force_x, force_y);

      // Reaction on the wall: -force, at the contact point.
      if (is_edge) {
        const std::uint32_t s = s_or_v;
        const std::uint32_t a = walls.node_a[s], e = walls.node_b[s];
        const double mx = 0.5 * (nd.x[a] + nd.x[e]), my = 0.5 * (nd.y[a] + nd.y[e]);
        walls.force_x[s] -= force_x;
        walls.force_y[s] -= force_y;
        walls.moment[s] += (fc.px - mx) * (-force_y) - (fc.py - my) * (-force_x);
        walls.contact_count[s] += 1;
        walls.stiffness_sum[s] += pp.kn;
        walls.node_stiffness[a] += (1.0 - fc.t) * pp.kn;
        walls.node_stiffness[e] += fc.t * pp.kn;
      } else {
        const std::uint32_t v = s_or_v;
        const std::uint32_t q0 = walls.node_segment_start[v], q1 = walls.node_segment_start[v + 1];
        const double share = 1.0 / static_cast<double>(q1 - q0);
        for (std::uint32_t q = q0; q < q1; ++q) {
          const std::uint32_t s = walls.node_segment_list[q];
          const std::uint32_t a = walls.node_a[s], e = walls.node_b[s];
          const double mx = 0.5 * (nd.x[a] + nd.x[e]), my = 0.5 * (nd.y[a] + nd.y[e]);
          walls.force_x[s] -= share * force_x;
          walls.force_y[s] -= share * force_y;
          walls.moment[s] += share * ((fc.px - mx) * (-force_y) - (fc.py - my) * (-force_x));
          walls.contact_count[s] += 1;
          walls.stiffness_sum[s] += share * pp.kn;
        }
        walls.node_stiffness[v] += pp.kn;
      }

      contacts.ball.push_back(b);
      contacts.feature.push_back(fc.feature);
      contacts.shear_force.push_back(shear);
      contacts.rolling_moment.push_back(rolling);
      contacts.normal_force.push_back(fn);
      contacts.overlap.push_back(overlap);
      contacts.point_x.push_back(fc.px);
      contacts.point_y.push_back(fc.py);
      contacts.normal_x.push_back(nx);
      contacts.normal_y.push_back(ny);
    }
    k = k_end;
  }
}

}  // namespace demfdm::dem
