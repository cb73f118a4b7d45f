#include "demfdm/fdm_coupled/unit_cell_limits.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "demfdm/fdm/grid_generation.hpp"

namespace demfdm::fdm_coupled {
namespace {

// MemTotal of /proc/meminfo in bytes, 0 when unknown.
double machine_memory() {
  std::ifstream meminfo("/proc/meminfo");
  std::string line;
  while (std::getline(meminfo, line)) {
    std::istringstream fields(line);
    std::string name;
    double kib = 0.0;
    if (fields >> name >> kib && name == "MemTotal:") return kib * 1024.0;
  }
  return 0.0;
}

// The lines fdm::graded_lines makes from start to end over `zones` zones at `ratio`: finite and strictly increasing?
bool graded_lines_resolved(double start, double end, std::int32_t zones, double ratio) {
  std::vector<double> lines;
  try {
    lines = fdm::graded_lines(start, end, zones, ratio);
  } catch (const std::invalid_argument&) {
    return false;
  }
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (!std::isfinite(lines[i]) || (i > 0 && !(lines[i] > lines[i - 1]))) return false;
  }
  return true;
}

}  // namespace

void check_unit_cell_limits(const ScenarioTable& root, const fdm_config::UnitCellScene& scene) {
  const auto& g = scene.grid;
  const bool floating = g.column_length < g.height;
  // Zones under the column: below a floating one, and the whole column's with column.model = "continuum".
  const bool under_column = floating || scene.column.is_continuum();
  const double across = static_cast<double>(g.zones_across) + (under_column ? g.zones_under_column : 0);
  const double along = static_cast<double>(g.zones_along_column) + (floating ? g.zones_below_tip : 0);
  const double bytes = across * along * kBytesPerZone;
  const double memory = machine_memory();
  if (memory > 0.0 && bytes > kMemoryShare * memory) {
    throw root.error("clay.grid.zones_across",
                     fmt::format("x zones_along_column: {:.0f} x {:.0f} zones need about {:.1f} GB ({} B per zone), "
                                 "more than {:.0f} % of this machine's {:.1f} GB",
                                 across, along, bytes / 1e9, kBytesPerZone, kMemoryShare * 100.0, memory / 1e9));
  }
  if (!scene.cell.has_column()) return;
  if (!graded_lines_resolved(g.column_half_width, g.cell_half_width, g.zones_across, g.across_ratio)) {
    throw root.error("clay.grid.zones_across",
                     fmt::format("= {} with across_ratio = {}: the zones next to the column become narrower than "
                                 "the coordinates can resolve; use fewer zones or an across_ratio closer to 1",
                                 g.zones_across, g.across_ratio));
  }
  const double tip = floating ? g.height - g.column_length : 0.0;
  if (!graded_lines_resolved(tip, g.height, g.zones_along_column, 1.0 / g.along_ratio)) {
    throw root.error("clay.grid.zones_along_column",
                     fmt::format("= {} with along_ratio = {}: the zones along the column become narrower than the "
                                 "coordinates can resolve; use fewer zones or an along_ratio closer to 1",
                                 g.zones_along_column, g.along_ratio));
  }
}

}  // namespace demfdm::fdm_coupled
