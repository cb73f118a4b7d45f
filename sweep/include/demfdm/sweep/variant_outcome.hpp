#pragma once
#include <array>
#include <cstddef>
#include <optional>
#include <string>

#include "demfdm/fdm_coupled/unit_cell_results.hpp"
#include "demfdm/sweep/sweep_plan.hpp"

namespace demfdm::sweep {

// How one variant ended, put together from its two ranks: the FDM rank knows its exit code, the summary
// and the wall time, the DEM rank its own exit code.
struct VariantOutcome {
  bool ran_fdm = false, ran_dem = false;
  int fdm_exit = -1, dem_exit = -1;
  std::optional<fdm_coupled::UnitCellSummary> summary;
  double wall_time = 0.0;  // s, the FDM rank's session from start to end (both sides take part all along)

  // The worst of the two sides, as scripts/demfdm run reports it (a side that did not report counts as 1).
  int exit_code() const;

  // A fixed-size record of doubles for MPI_Gather (every value is exact in a double).
  static constexpr std::size_t kFields = 12;
  std::array<double, kFields> pack() const;
  // Merges a record from another rank into this one (each side fills its own fields).
  void merge(const std::array<double, kFields>& record);
};

// DIR/sweep.csv: one row per variant (in plan order) with its overridden values, the final state of its
// summary, cycles, wall time and exit codes. Throws std::runtime_error naming the file when it cannot write.
void write_sweep_table(const SweepPlan& plan, const std::vector<VariantOutcome>& outcomes, const std::string& path);

}  // namespace demfdm::sweep
