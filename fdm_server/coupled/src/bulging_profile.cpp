#include "demfdm/fdm_coupled/bulging_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace demfdm::fdm_coupled {
namespace {

// Integral over [lo, hi] of the piecewise-linear u(s) through (s_i, u_i), s increasing, lo >= s_0, hi <= s_n.
double integrate_polyline(const std::vector<double>& s, const std::vector<double>& u, double lo, double hi) {
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    const double a = std::max(lo, s[i]);
    const double b = std::min(hi, s[i + 1]);
    if (b <= a) continue;
    const double span = s[i + 1] - s[i];
    const double ua = u[i] + (u[i + 1] - u[i]) * (a - s[i]) / span;
    const double ub = u[i] + (u[i + 1] - u[i]) * (b - s[i]) / span;
    sum += 0.5 * (ua + ub) * (b - a);  // trapezoid: exact for a linear piece
  }
  return sum;
}

}  // namespace

BulgingProfile window_averaged_bulging(const std::vector<double>& x, const std::vector<double>& y,
                                       double column_half_width, double window) {
  if (x.size() != y.size()) throw std::invalid_argument("bulging profile: x and y differ in length");
  if (!(window >= 0.0)) throw std::invalid_argument("bulging profile: the window must be >= 0");
  BulgingProfile p;
  if (x.empty()) return p;
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return y[a] > y[b]; });
  const double top = y[order.front()];
  std::vector<double> depth, u;
  for (std::size_t i : order) {
    depth.push_back(top - y[i]);
    u.push_back(x[i] - column_half_width);
  }
  const double bottom = depth.back();
  p.depth = depth;
  p.displacement.resize(depth.size());
  for (std::size_t i = 0; i < depth.size(); ++i) {
    const double lo = std::max(0.0, depth[i] - 0.5 * window);
    const double hi = std::min(bottom, depth[i] + 0.5 * window);
    p.displacement[i] = hi > lo ? integrate_polyline(depth, u, lo, hi) / (hi - lo) : u[i];
  }
  return p;
}

BulgingSummary summarize_bulging(const BulgingProfile& p) {
  BulgingSummary s;
  if (p.displacement.empty()) return s;
  const auto imax = static_cast<std::size_t>(
      std::max_element(p.displacement.begin(), p.displacement.end()) - p.displacement.begin());
  if (!(p.displacement[imax] > 0.0)) return s;
  s.max_bulging = p.displacement[imax];
  s.depth_of_max_bulging = p.depth[imax];
  s.bulging_depth = s.depth_of_max_bulging;
  for (std::size_t i = 0; i < p.depth.size(); ++i) {
    if (p.displacement[i] >= 0.5 * s.max_bulging) s.bulging_depth = std::max(s.bulging_depth, p.depth[i]);
  }
  return s;
}

double bulging_roughness(const std::vector<double>& x, const std::vector<double>& y, double column_half_width) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (x.size() != y.size() || x.size() < 3) return nan;
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return y[a] > y[b]; });
  double mean = 0.0;
  for (std::size_t i : order) mean += x[i] - column_half_width;
  mean /= static_cast<double>(order.size());
  if (!(mean > 0.0)) return nan;
  double sum = 0.0;
  for (std::size_t k = 1; k + 1 < order.size(); ++k) {
    const double d2 = x[order[k - 1]] - 2.0 * x[order[k]] + x[order[k + 1]];  // b cancels
    sum += d2 * d2;
  }
  return std::sqrt(sum / static_cast<double>(order.size() - 2)) / mean;
}

}  // namespace demfdm::fdm_coupled
