#include "demfdm/fdm/grid_generation.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace demfdm::fdm {

std::vector<double> graded_lines(double start, double end, std::int32_t zones, double ratio) {
  if (zones < 1 || zones > 1000000) {
    throw std::invalid_argument("graded_lines: zone count " + std::to_string(zones) + " outside 1..1000000");
  }
  if (!(ratio > 0.0) || !std::isfinite(ratio) || !std::isfinite(start) || !std::isfinite(end) || start == end) {
    throw std::invalid_argument("graded_lines: needs finite start != end and ratio > 0");
  }
  // First size s0 from the geometric sum s0 (1 + r + ... + r^(n-1)) = end - start.
  double sum = 0.0;
  double term = 1.0;
  for (std::int32_t k = 0; k < zones; ++k) {
    sum += term;
    term *= ratio;
  }
  const double first = (end - start) / sum;
  std::vector<double> lines(static_cast<std::size_t>(zones) + 1);
  lines[0] = start;
  double size = first;
  for (std::int32_t k = 1; k < zones; ++k) {
    lines[k] = lines[k - 1] + size;
    size *= ratio;
  }
  lines[zones] = end;  // exact end point, no accumulated rounding
  return lines;
}

std::vector<double> join_lines(const std::vector<double>& first, const std::vector<double>& second) {
  if (first.empty() || second.empty() || first.back() != second.front()) {
    throw std::invalid_argument("join_lines: the second set must start where the first ends");
  }
  std::vector<double> lines = first;
  lines.insert(lines.end(), second.begin() + 1, second.end());
  return lines;
}

namespace {
void require_increasing(const std::vector<double>& lines, const char* what) {
  if (lines.size() < 2) throw std::invalid_argument(std::string(what) + ": needs at least 2 lines");
  for (std::size_t k = 1; k < lines.size(); ++k) {
    if (!(lines[k] > lines[k - 1]) || !std::isfinite(lines[k])) {
      throw std::invalid_argument(std::string(what) + ": lines must be finite and strictly increasing (line " +
                                  std::to_string(k) + ")");
    }
  }
}
}  // namespace

Grid make_rectangular_grid(const std::vector<double>& x_lines, const std::vector<double>& y_lines) {
  return make_structured_grid(x_lines, y_lines, [](std::int32_t, std::int32_t) { return true; });
}

Grid make_structured_grid(const std::vector<double>& x_lines, const std::vector<double>& y_lines,
                          const std::function<bool(std::int32_t, std::int32_t)>& keep_zone) {
  require_increasing(x_lines, "grid x lines");
  require_increasing(y_lines, "grid y lines");
  const auto nx1 = static_cast<std::int64_t>(x_lines.size());
  const auto ny1 = static_cast<std::int64_t>(y_lines.size());
  if (nx1 * ny1 > 50'000'000) throw std::invalid_argument("grid: more than 5e7 nodes requested");
  const auto nx = static_cast<std::int32_t>(nx1 - 1);
  const auto ny = static_cast<std::int32_t>(ny1 - 1);
  std::vector<std::int32_t> node_id(static_cast<std::size_t>(nx1 * ny1), -1);
  std::vector<std::uint8_t> kept(static_cast<std::size_t>(nx) * ny, 0);
  for (std::int32_t j = 0; j < ny; ++j) {
    for (std::int32_t i = 0; i < nx; ++i) {
      if (!keep_zone(i, j)) continue;
      kept[static_cast<std::size_t>(j) * nx + i] = 1;
      node_id[j * nx1 + i] = node_id[j * nx1 + i + 1] = node_id[(j + 1) * nx1 + i] = node_id[(j + 1) * nx1 + i + 1] = 0;
    }
  }
  Grid grid;
  std::int32_t next = 0;
  for (std::int64_t j = 0; j < ny1; ++j) {
    for (std::int64_t i = 0; i < nx1; ++i) {
      if (node_id[j * nx1 + i] < 0) continue;
      node_id[j * nx1 + i] = next++;
      grid.x.push_back(x_lines[i]);
      grid.y.push_back(y_lines[j]);
    }
  }
  for (std::int32_t j = 0; j < ny; ++j) {
    for (std::int32_t i = 0; i < nx; ++i) {
      if (!kept[static_cast<std::size_t>(j) * nx + i]) continue;
      grid.zone_nodes.push_back(node_id[j * nx1 + i]);
      grid.zone_nodes.push_back(node_id[j * nx1 + i + 1]);
      grid.zone_nodes.push_back(node_id[(j + 1) * nx1 + i + 1]);
      grid.zone_nodes.push_back(node_id[(j + 1) * nx1 + i]);
    }
  }
  validate_grid(grid);
  return grid;
}

Grid make_quarter_annulus(const std::vector<double>& radii, std::int32_t tangential_zones) {
  require_increasing(radii, "annulus radii");
  if (!(radii[0] > 0.0)) throw std::invalid_argument("annulus radii: inner radius must be > 0");
  if (tangential_zones < 1 || tangential_zones > 100000) {
    throw std::invalid_argument("annulus: tangential zone count outside 1..100000");
  }
  const auto nr1 = static_cast<std::int32_t>(radii.size());
  Grid grid;
  for (std::int32_t j = 0; j <= tangential_zones; ++j) {
    // Exact axis nodes: cos(pi/2) is not 0 in floating point, and symmetry fixities rely on x = 0 there.
    const double theta = 0.5 * std::numbers::pi * j / tangential_zones;
    const double c = (j == tangential_zones) ? 0.0 : std::cos(theta);
    const double s = (j == 0) ? 0.0 : (j == tangential_zones ? 1.0 : std::sin(theta));
    for (std::int32_t i = 0; i < nr1; ++i) {
      grid.x.push_back(radii[i] * c);
      grid.y.push_back(radii[i] * s);
    }
  }
  for (std::int32_t j = 0; j < tangential_zones; ++j) {
    for (std::int32_t i = 0; i + 1 < nr1; ++i) {
      grid.zone_nodes.push_back(j * nr1 + i);
      grid.zone_nodes.push_back(j * nr1 + i + 1);
      grid.zone_nodes.push_back((j + 1) * nr1 + i + 1);
      grid.zone_nodes.push_back((j + 1) * nr1 + i);
    }
  }
  validate_grid(grid);
  return grid;
}

}  // namespace demfdm::fdm
