#pragma once
#include <string>

namespace demfdm::fdm_server {

struct StandaloneOptions {
  std::string scene_path;
  std::string out_dir;
  bool quiet = false;  // no progress display
};

// Runs a standalone FDM scene and writes DIR/fdm.h5 (grid, snapshots of zone stress/strain, plastic state,
// pore pressure, displacements; histories; scene text and code version as attributes; flushed as it goes),
// DIR/fdm.xdmf for ParaView and DIR/fdm_checkpoint.bin (restart state at the end).
// Throws demfdm::ScenarioError for scene problems, demfdm::InstabilityError and std::runtime_error for
// run-time failures. A Ctrl-C stop ends the run after the current cycle with the files closed cleanly.
void run_standalone(const StandaloneOptions& options);

}  // namespace demfdm::fdm_server
