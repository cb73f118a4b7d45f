#include "demfdm/dem/measurement.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace demfdm::dem {

namespace {
// Area of the intersection of two circles (radii R, r, centre distance d).
double lens_area(double R, double r, double d) {
  if (d >= R + r) return 0.0;
  if (d <= std::fabs(R - r)) {
    const double m = std::min(R, r);
    return std::numbers::pi * m * m;
  }
  const double a = std::clamp((d * d + r * r - R * R) / (2.0 * d * r), -1.0, 1.0);
  const double b = std::clamp((d * d + R * R - r * r) / (2.0 * d * R), -1.0, 1.0);
  const double k = (-d + r + R) * (d + r - R) * (d - r + R) * (d + r + R);
  return r * r * std::acos(a) + R * R * std::acos(b) - 0.5 * std::sqrt(std::max(k, 0.0));
}

bool inside(const MeasurementCircle& c, double x, double y) {
  const double dx = x - c.x, dy = y - c.y;
  return dx * dx + dy * dy <= c.radius * c.radius;
}
}  // namespace

double porosity(const BallState& balls, const MeasurementCircle& circle) {
  double solid = 0.0;
  for (std::size_t i = 0; i < balls.size(); ++i) {
    solid += lens_area(circle.radius, balls.radius[i], std::hypot(balls.x[i] - circle.x, balls.y[i] - circle.y));
  }
  return 1.0 - solid / (std::numbers::pi * circle.radius * circle.radius);
}

std::array<double, 4> average_stress(const Model& model, const MeasurementCircle& circle) {
  const ContactReport contacts = model.contacts();
  const BallState& balls = model.balls();
  std::array<double, 4> s{0.0, 0.0, 0.0, 0.0};
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    if (!inside(circle, contacts.point_x[c], contacts.point_y[c])) continue;
    const double nx = contacts.normal_x[c], ny = contacts.normal_y[c];
    const double fn = contacts.normal_force[c], fs = contacts.shear_force[c];
    const double f[2] = {fn * nx - fs * ny, fn * ny + fs * nx};
    double l[2];
    if (contacts.with_wall[c]) {
      const std::uint32_t b = contacts.first[c];
      l[0] = balls.x[b] - contacts.point_x[c];
      l[1] = balls.y[b] - contacts.point_y[c];
    } else {
      const std::uint32_t i = contacts.first[c], j = contacts.second[c];
      l[0] = balls.x[j] - balls.x[i];
      l[1] = balls.y[j] - balls.y[i];
    }
    s[0] += l[0] * f[0];
    s[1] += l[0] * f[1];
    s[2] += l[1] * f[0];
    s[3] += l[1] * f[1];
  }
  const double volume = std::numbers::pi * circle.radius * circle.radius * model.settings().thickness;
  for (double& v : s) v /= volume;
  return s;
}

double coordination_number(const Model& model, const MeasurementCircle& circle) {
  const BallState& balls = model.balls();
  const ContactReport contacts = model.contacts();
  std::vector<std::uint32_t> count(balls.size(), 0);
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    ++count[contacts.first[c]];
    if (!contacts.with_wall[c]) ++count[contacts.second[c]];
  }
  std::size_t n = 0, total = 0;
  for (std::size_t i = 0; i < balls.size(); ++i) {
    if (!inside(circle, balls.x[i], balls.y[i])) continue;
    ++n;
    total += count[i];
  }
  return n > 0 ? static_cast<double>(total) / static_cast<double>(n) : 0.0;
}

}  // namespace demfdm::dem
