#include "demfdm/dem/wall_contact_kernel.hpp"

#include <algorithm>
#include <cmath>

#include "demfdm/dem/contact_law.hpp"

namespace demfdm::dem {

namespace {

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

// Pass 1, the same for every feature set: the wall features each ball touches (closest-feature rule) and the
// history each contact inherits, in ball order, into scratch.touching.
void find_wall_contacts(const BallState& balls, const WallSystem& walls, const NeighbourList& list,
                        const WallContactList& previous, WallContactScratch& scratch) {
  // Kept between cycles: once grown to the largest contact count, no cycle allocates.
  std::vector<WallFeatureContact>& touching = scratch.touching;
  std::vector<char>& previous_used = scratch.previous_used;
  std::vector<std::uint32_t>& vertices_seen = scratch.vertices_seen;
  touching.clear();
  previous_used.assign(previous.size(), 0);
  std::size_t prev_cursor = 0;

  const WallNodes& nd = walls.nodes;
  const std::size_t candidate_count = list.wall_ball.size();

  std::size_t k = 0;
  while (k < candidate_count) {
    const std::uint32_t b = list.wall_ball[k];
    std::size_t k_end = k;
    while (k_end < candidate_count && list.wall_ball[k_end] == b) ++k_end;
    const double cx = balls.x[b], cy = balls.y[b], r = balls.radius[b];

    const std::size_t first_of_ball = touching.size();
    vertices_seen.clear();
    for (std::size_t c = k; c < k_end; ++c) {
      const std::uint32_t s = list.wall_segment[c];
      const double t = projection(walls, s, cx, cy);
      if (t > 0.0 && t < 1.0) {
        const std::uint32_t a = walls.node_a[s], e = walls.node_b[s];
        const double px = nd.x[a] + t * (nd.x[e] - nd.x[a]);
        const double py = nd.y[a] + t * (nd.y[e] - nd.y[a]);
        const double dist = std::hypot(cx - px, cy - py);
        if (dist < r) touching.push_back({b, 2u * s, px, py, t, dist, 0.0, 0.0});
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
      if (!shadowed) touching.push_back({b, 2u * v + 1u, nd.x[v], nd.y[v], 0.0, dist, 0.0, 0.0});
    }

    // Previous contacts of this ball (both lists are ordered by ball).
    while (prev_cursor < previous.size() && previous.ball[prev_cursor] < b) ++prev_cursor;
    std::size_t prev_end = prev_cursor;
    while (prev_end < previous.size() && previous.ball[prev_end] == b) ++prev_end;

    for (std::size_t c = first_of_ball; c < touching.size(); ++c) {
      WallFeatureContact& fc = touching[c];
      // History: same feature first, else an adjacent one (the contact slid over a joint).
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
        fc.shear_force = previous.shear_force[match];
        fc.rolling_moment = previous.rolling_moment[match];
      }
    }
    k = k_end;
  }
}

// Pass 2: the contact law on every contact pass 1 found, one instantiation per feature set
// (contact_features.hpp). `contacts` has one row per contact already; every column is written here.
struct WallContactKernel {
  template <ContactFeatures F>
  static void run(BallState& balls, WallSystem& walls, const std::vector<PairParameters>& wall_parameters,
                  const std::vector<WallFeatureContact>& touching, WallContactList& contacts, double dt,
                  ContactPassResult& result) {
    const WallNodes& nd = walls.nodes;
    for (std::size_t c = 0; c < touching.size(); ++c) {
      const WallFeatureContact& fc = touching[c];
      const std::uint32_t b = fc.ball;
      const double cx = balls.x[b], cy = balls.y[b], r = balls.radius[b];
      const bool is_edge = (fc.feature & 1u) == 0;
      const std::uint32_t s_or_v = fc.feature >> 1;
      const std::uint8_t mat = is_edge ? walls.material[s_or_v]
                                       : walls.material[walls.node_segment_list[walls.node_segment_start[s_or_v]]];
      const PairParameters& pp = wall_parameters[mat];
      double shear = fc.shear_force, rolling = fc.rolling_moment;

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
      const double fn_elastic = normal_elastic_force(pp, overlap);
      double fn = fn_elastic;
      // The wall is rigid: m* = the ball's inertial mass (as for ball pairs: density scaling keeps the damping ratio).
      double mstar = 0.0;
      if constexpr (F.viscous) {
        mstar = 1.0 / balls.inv_inertial_mass[b];
        const double vn = dvx * nx + dvy * ny;
        const double cn = normal_damping_coefficient(pp, mstar);
        fn -= cn * vn;
        if constexpr (F.energy) result.viscous_dissipation += dashpot_dissipation(cn, vn, dt);
      }
      double force_x = fn * nx, force_y = fn * ny;  // on the ball
      double ft = 0.0;
      const double lever = fc.distance;  // centre to the wall contact point
      if constexpr (F.shear) {
        double vt = -dvx * ny + dvy * nx;
        if constexpr (F.rotation) vt -= balls.omega[b] * lever;
        const double trial = spring_trial(shear, pp.ks, vt, dt);
        const CappedSpring fs = coulomb_cap(trial, shear_limit(pp, fn_elastic));
        if constexpr (F.energy) {
          if (fs.sliding) result.friction_dissipation += slip_dissipation(shear, fs, pp.ks);
        }
        shear = fs.value;
        ft = fs.value;
        if constexpr (F.viscous) {
          if (shear_dashpot_acts(pp, fs.sliding)) {
            const double cs = shear_damping_coefficient(pp, mstar);
            ft -= cs * vt;
            if constexpr (F.energy) result.viscous_dissipation += dashpot_dissipation(cs, vt, dt);
          }
        }
        force_x -= ft * ny;
        force_y += ft * nx;
      } else {
        shear = 0.0;
      }
      double ball_moment = F.rotation ? -lever * ft : 0.0;
      if constexpr (F.rolling && F.rotation) {
        const double kr = rolling_stiffness(pp, r);  // Rbar = r against a wall
        const double trial = spring_trial(rolling, kr, balls.omega[b], dt);
        const CappedSpring mr = coulomb_cap(trial, rolling_limit(pp, r, fn_elastic));
        if constexpr (F.energy) {
          if (mr.sliding && kr > 0.0) result.friction_dissipation += slip_dissipation(rolling, mr, kr);
        }
        rolling = mr.value;
        ball_moment += mr.value;
      } else {
        rolling = 0.0;
      }
      balls.fx[b] += force_x;
      balls.fy[b] += force_y;
      balls.moment[b] += ball_moment;
      if constexpr (F.energy) result.wall_work += (force_x * wvx + force_y * wvy) * dt;
      ++result.contact_count;
      if (ratio > 0.0) result.normal_force_sum += std::hypot(force_x, force_y);

      // The stiffness this contact adds to the rows of the wall nodes it loads, for the peer's mass scaling
      // (SPEC.md 5.7): the Gershgorin row sum of K = kn n n^T + ks t t^T in a node's x or y row, the larger,
      // times 2 w for a node carrying the weight w of the force (w^2 on its own row, w w' on the other node's,
      // w on the ball's: w (w + w' + 1) = 2 w).
      const double ks_acting = F.shear ? pp.ks : 0.0;
      const double k_xx = pp.kn * nx * nx + ks_acting * ny * ny, k_yy = pp.kn * ny * ny + ks_acting * nx * nx;
      const double k_xy = std::abs((pp.kn - ks_acting) * nx * ny);
      const double row_sum = 2.0 * std::max(k_xx + k_xy, k_yy + k_xy);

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
        walls.node_stiffness[a] += (1.0 - fc.t) * row_sum;
        walls.node_stiffness[e] += fc.t * row_sum;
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
        walls.node_stiffness[v] += row_sum;
      }

      contacts.ball[c] = b;
      contacts.feature[c] = fc.feature;
      contacts.shear_force[c] = shear;
      contacts.rolling_moment[c] = rolling;
      contacts.normal_force[c] = fn;
      contacts.overlap[c] = overlap;
      contacts.point_x[c] = fc.px;
      contacts.point_y[c] = fc.py;
      contacts.normal_x[c] = nx;
      contacts.normal_y[c] = ny;
    }
  }
};

}  // namespace

void wall_contact_forces(BallState& balls, WallSystem& walls, const NeighbourList& list,
                         const std::vector<PairParameters>& wall_parameters, const WallContactList& previous,
                         WallContactList& contacts, WallContactScratch& scratch, double dt,
                         const ContactFeatures& features, ContactPassResult& result) {
  std::fill(walls.force_x.begin(), walls.force_x.end(), 0.0);
  std::fill(walls.force_y.begin(), walls.force_y.end(), 0.0);
  std::fill(walls.moment.begin(), walls.moment.end(), 0.0);
  std::fill(walls.contact_count.begin(), walls.contact_count.end(), 0u);
  std::fill(walls.stiffness_sum.begin(), walls.stiffness_sum.end(), 0.0);
  std::fill(walls.node_stiffness.begin(), walls.node_stiffness.end(), 0.0);
  find_wall_contacts(balls, walls, list, previous, scratch);
  contacts.resize(scratch.touching.size());
  kContactKernels<WallContactKernel>[contact_feature_index(features)](balls, walls, wall_parameters, scratch.touching,
                                                                      contacts, dt, result);
}

}  // namespace demfdm::dem
