#pragma once
#include <chrono>
#include <cstdint>
#include <string>

#include "demfdm/fdm_coupled/unit_cell_results.hpp"

namespace demfdm::fdm_coupled {

// The JSON progress lines on stdout that scripts/demfdm reads (a "progress" event at most every 250 ms, and a
// "done" event at the end), or nothing when disabled.
class ProgressLines {
 public:
  explicit ProgressLines(bool enabled) : enabled_(enabled), last_(std::chrono::steady_clock::now()) {}
  // A progress event for the row just recorded; `force` ignores the 250 ms spacing.
  void report(std::uint64_t cycle, const UnitCellHistoryRow& row, double target, bool loading, bool force);
  void done(std::uint64_t cycles, double settlement, const std::string& completion);

 private:
  bool enabled_ = true;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace demfdm::fdm_coupled
