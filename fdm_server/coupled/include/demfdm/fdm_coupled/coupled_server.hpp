#pragma once
#include <optional>
#include <string>

#include "demfdm/fdm_coupled/unit_cell_results.hpp"
#include "demfdm/protocol/server_command_line.hpp"

namespace demfdm::fdm_coupled {

// fdm_server without a subcommand: serves the FDM side of a coupled unit-cell run (the scene from --scene,
// or the built-in default scene), writing results.h5 and summary.json into --out. Returns the exit code
// (0, 1, 2, 3 as everywhere).
int serve_coupled(const protocol::ServerOptions& options);

// What serve_coupled does, over the transport `open_transport` returns when it is given (demfdm_sweep: one
// pair's MPI communicator), else over the options' --listen/--connect address. Gives the exit code and the
// summary written to summary.json (none when the run stopped before the FDM side was set up).
struct CoupledServeResult {
  int exit_code = 0;
  std::optional<UnitCellSummary> summary;
};
CoupledServeResult serve_coupled_session(const protocol::ServerOptions& options,
                                         const protocol::TransportOpener& open_transport);

// `fdm_server validate SCENE`: reads the scene as `fdm_server` would run it (a unit-cell scene, one with
// [cell], as the coupled mode and the untreated run read it; else a standalone scene); 0 when valid, 2 with
// the `scenario error:` line otherwise.
int validate_scene(const std::string& path);

// `fdm_server validate --print-owned-tables`: the top-level tables the FDM side owns in a unit-cell scene,
// one per line (scripts/demfdm validate checks every table of a scene has exactly one owner).
int print_owned_tables();

// Runs the clay-only cell of a unit-cell scene (no column, same clay and loading) into `out_dir`:
// the untreated reference of a coupled run. With column.model = "continuum" the column stays, in the same grid
// (the continuum column to compare the DEM column with). `time_step` s per cycle (the coupled run's, for a
// like-for-like loading rate).
int run_untreated_cell(const std::string& path, const std::string& out_dir, double time_step, bool quiet);

// True when the file is a unit-cell scene (has a [cell] table), as opposed to a standalone FDM scene.
bool is_unit_cell_scene(const std::string& path);

}  // namespace demfdm::fdm_coupled
