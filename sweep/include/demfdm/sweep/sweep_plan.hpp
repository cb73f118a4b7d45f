#pragma once
#include <string>
#include <vector>

namespace demfdm::sweep {

// One variant of a sweep: its name (also the name of its folder under the sweep's output directory) and the
// values it overrides, as TOML text, one per key of SweepPlan::keys ("" where it keeps the base value).
struct SweepVariant {
  std::string name;
  std::vector<std::string> values;
};

// What demfdm_sweep runs, as scripts/demfdm sweep wrote it to DIR/sweep_plan.toml after checking every
// variant (each DIR/<name>/scenario.toml and DIR/<name>/session.token exist):
//   out_dir = "DIR"            absolute
//   io_timeout = 30.0          s, each side's tolerance of a silent peer
//   keys = ["cell.column_length", ...]
//   [[variant]]
//   name = "L100"
//   values = ["0.1", ...]
struct SweepPlan {
  std::string source;  // the plan file, for messages
  std::string out_dir;
  double io_timeout_seconds = 30.0;
  std::vector<std::string> keys;
  std::vector<SweepVariant> variants;

  std::string variant_dir(std::size_t i) const;
};

// Reads a plan; throws ScenarioError naming the file and the key when it is not one.
SweepPlan read_sweep_plan(const std::string& path);

}  // namespace demfdm::sweep
