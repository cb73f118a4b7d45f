#pragma once
#include <cstdint>
#include <string>

namespace demfdm::fdm_server {

struct StandaloneOptions {
  std::string scene_path;
  std::string out_dir;
  bool quiet = false;  // no progress display
  // Continue from a checkpoint written by an earlier run of the same scene (the scene hash must match);
  // the continued run is bitwise identical to an uninterrupted one. Output goes to out_dir afresh.
  std::string restart_path;
  // Stop after this cycle (as a Ctrl-C stop would), leaving a checkpoint; -1: run to the end.
  std::int64_t stop_at_cycle = -1;
};

// Runs a standalone FDM scene and writes DIR/fdm.h5 (grid, snapshots of zone stress/strain, plastic state,
// pore pressure, displacements; histories; scene text and code version as attributes; flushed as it goes),
// DIR/fdm.xdmf for ParaView and DIR/fdm_checkpoint.bin (restart state: where the run is in its stages, then
// fdm::write_checkpoint of the model), written at the end and on a stop.
// Throws demfdm::ScenarioError for scene problems, demfdm::InstabilityError and std::runtime_error for
// run-time failures. A Ctrl-C stop ends the run after the current cycle with the files closed cleanly.
void run_standalone(const StandaloneOptions& options);

}  // namespace demfdm::fdm_server
