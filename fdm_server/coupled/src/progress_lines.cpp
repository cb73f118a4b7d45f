#include "demfdm/fdm_coupled/progress_lines.hpp"

#include <cstdio>

namespace demfdm::fdm_coupled {

void ProgressLines::report(std::uint64_t cycle, const UnitCellHistoryRow& row, double target, bool loading,
                           bool force) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_ < std::chrono::milliseconds(250)) return;
  last_ = now;
  std::printf(
      "{\"event\": \"progress\", \"cycle\": %llu, \"settlement\": %.9g, \"target\": %.9g, \"stress_total\": %.9g, "
      "\"loading\": %s}\n",
      static_cast<unsigned long long>(cycle), row.settlement, target, row.stress_total, loading ? "true" : "false");
  std::fflush(stdout);
}

void ProgressLines::done(std::uint64_t cycles, double settlement, const std::string& completion) {
  if (!enabled_) return;
  std::printf("{\"event\": \"done\", \"cycle\": %llu, \"settlement\": %.9g, \"completion\": \"%s\"}\n",
              static_cast<unsigned long long>(cycles), settlement, completion.c_str());
  std::fflush(stdout);
}

}  // namespace demfdm::fdm_coupled
