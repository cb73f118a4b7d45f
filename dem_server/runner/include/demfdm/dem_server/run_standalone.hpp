#pragma once
#include <string>

namespace demfdm::dem_server {

struct StandaloneOptions {
  std::string scene_path;
  std::string out_dir;
  bool quiet = false;
  std::string restart_path;  // a run checkpoint of the same scenario: continue its loading phase
};

// Runs a standalone DEM scene ([dem] scene = "biaxial" or "column_in_box") and writes its output to out_dir.
// Throws ScenarioError (bad scene: exit 2), dem::TimestepRefusedError (exit 2), demfdm::InstabilityError
// (exit 1), std::runtime_error (exit 1). Returns false when stopped early by SIGINT/SIGTERM (output is complete
// up to the stop and flushed). Restart files: DIR/restart.bin at the end, DIR/restart_<cycle>.bin every
// [dem.output] checkpoint_interval cycles of the loading phase; a restarted run writes a new dem.h5 whose history
// starts at the restart.
bool run_standalone(const StandaloneOptions& options);

}  // namespace demfdm::dem_server
