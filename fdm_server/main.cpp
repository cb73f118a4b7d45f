// fdm_server: the FDM (continuum) side of demfdm.
//   fdm_server [--listen ADDR | --connect ADDR] [--token-file F] [--io-timeout S] [--scene FILE] [--out DIR]
//       serves the FDM side of a coupled unit-cell run (protocol/SPEC.md section 8)
//   fdm_server run SCENE.toml --out DIR [--time-step S]
//       a standalone FDM scene; for a unit-cell scene (one with [cell]) its clay alone, without the column:
//       the untreated reference of the coupled run; with column.model = "continuum", clay and column in one grid
//   fdm_server validate SCENE.toml
//       checks a scene as fdm_server reads it (exit 0, or 2 with the error)
//   fdm_server validate --print-owned-tables
//       the top-level tables of a unit-cell scene whose keys the FDM side owns, one per line
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "demfdm/core/exit_codes.hpp"
#include "demfdm/core/instability_error.hpp"
#include "demfdm/common/scenario_error.hpp"
#include "demfdm/fdm_coupled/coupled_server.hpp"
#include "demfdm/fdm_server/run_standalone.hpp"
#include "demfdm/protocol/server_command_line.hpp"

int main(int argc, char** argv) {
  CLI::App app{"demfdm FDM server: explicit Lagrangian plane-strain continuum"};
  demfdm::protocol::ServerOptions server;
  demfdm::protocol::add_server_options(app, server);

  demfdm::fdm_server::StandaloneOptions options;
  double time_step = 1.0e-5;
  CLI::App* run = app.add_subcommand("run", "run a standalone FDM scene (or the untreated cell of a unit-cell scene)");
  run->add_option("scene", options.scene_path, "scene file (TOML)")->required();
  run->add_option("--out", options.out_dir, "output directory")->required();
  run->add_flag("--quiet", options.quiet, "no progress display");
  run->add_option("--restart", options.restart_path, "continue from a restart file (DIR/fdm_checkpoint.bin) of this scene");
  run->add_option("--stop-at-cycle", options.stop_at_cycle, "stop after this cycle, leaving a restart file");
  run->add_option("--time-step", time_step, "unit-cell scene: time step per cycle, s (default 1e-5)")
      ->check(CLI::PositiveNumber);
  std::string validate_path;
  bool print_owned_tables = false;
  CLI::App* validate = app.add_subcommand("validate", "check a scene (exit 0 valid, 2 invalid)");
  CLI::Option* validate_scene = validate->add_option("scene", validate_path, "scene file (TOML)");
  CLI::Option* owned = validate->add_flag("--print-owned-tables", print_owned_tables,
                                          "print the unit-cell scene's tables the FDM side owns, one per line");
  owned->excludes(validate_scene);
  validate->require_option(1);

  if (auto code = demfdm::protocol::parse_command_line(app, argc, argv)) return *code;
  if (validate->parsed()) {
    return print_owned_tables ? demfdm::fdm_coupled::print_owned_tables()
                              : demfdm::fdm_coupled::validate_scene(validate_path);
  }
  if (!run->parsed()) return demfdm::fdm_coupled::serve_coupled(server);

  if (demfdm::fdm_coupled::is_unit_cell_scene(options.scene_path)) {
    return demfdm::fdm_coupled::run_untreated_cell(options.scene_path, options.out_dir, time_step, options.quiet);
  }
  try {
    demfdm::fdm_server::run_standalone(options);
  } catch (const demfdm::ScenarioError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return demfdm::kExitUsageError;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "scenario error: %s: %s\n", options.scene_path.c_str(), e.what());
    return demfdm::kExitUsageError;
  } catch (const demfdm::InstabilityError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return demfdm::kExitRuntimeFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return demfdm::kExitRuntimeFailure;
  }
  return demfdm::kExitSuccess;
}
