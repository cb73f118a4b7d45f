#pragma once
#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace demfdm::fdm_coupled {

// The coupled run's checkpoint files in out_dir: the FDM side's fdm_checkpoint_cycle-NNNNNNNNNN.bin beside the
// DEM side's file, and out_dir/checkpoint.toml naming the last complete pair. Each file is written under a
// temporary name and renamed, and replacing the index is the commit point, so a crash at any moment leaves the
// last complete pair to resume from (scripts/demfdm resume DIR). The last two pairs are kept (the previous one
// in case the newest turns out unreadable).
class CheckpointPairs {
 public:
  // The run so far over all its launches, recorded in the index so that a resumed run's summary counts the
  // whole run.
  struct RunTotals {
    double wall_time = 0.0;
    std::uint64_t bytes_sent = 0, bytes_received = 0;
  };
  // What a resume continues from: this side's file and the totals of the launches before it.
  struct ResumePoint {
    std::string fdm_path;
    RunTotals earlier;
  };

  explicit CheckpointPairs(std::string out_dir) : out_dir_(std::move(out_dir)) {}

  // Writes the FDM file of `cycle` by `write` and returns its name (in out_dir).
  std::string write_fdm_file(std::uint64_t cycle, const std::function<void(std::ostream&)>& write) const;
  // Names the pair (this side's file, the DEM side's `dem_path`) in the index with the scenario's hash and the
  // run's totals, and drops pairs older than the previous one.
  void commit(std::uint64_t cycle, const std::string& fdm_name, const std::string& dem_path,
              std::uint64_t scenario_hash, const RunTotals& totals);

  // The FDM file the index names, for --resume; protocol::UsageError when there is no readable index or it was
  // written with another scenario (`scenario_source` names this run's in the message).
  ResumePoint fdm_file_to_resume(std::uint64_t scenario_hash, const std::string& scenario_source) const;

 private:
  std::string index_path() const;
  std::string out_dir_;
  std::vector<std::pair<std::string, std::string>> written_;  // (fdm, dem) files of this session
};

}  // namespace demfdm::fdm_coupled
