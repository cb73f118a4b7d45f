// dem_server: the DEM (discrete, 2D disks) side of demfdm.
//   dem_server [--listen ADDR | --connect ADDR] [--token-file F] [--io-timeout S] [--scene FILE] [--out DIR]
//       serves the DEM side of a coupled run (protocol/SPEC.md section 8)
//   dem_server run SCENE.toml --out DIR [--quiet] [--restart CHECKPOINT]
//       a standalone DEM scene (biaxial test, column in a box), optionally continued from a run checkpoint
//   dem_server validate SCENE.toml                  checks a standalone scene, or the DEM side's part of a coupled one
//   dem_server validate --print-owned-tables        the tables of a coupled scenario the DEM side owns, one a line
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "demfdm/core/exit_codes.hpp"
#include "demfdm/core/instability_error.hpp"
#include "demfdm/common/scenario_error.hpp"
#include "demfdm/dem/instability_error.hpp"
#include "demfdm/dem_config/table_ownership.hpp"
#include "demfdm/dem_config/validate_scene.hpp"
#include "demfdm/dem_coupled/coupled_dem_side.hpp"
#include "demfdm/dem_server/run_standalone.hpp"
#include "demfdm/protocol/server_command_line.hpp"

namespace {

// `dem_server validate SCENE`: exit 0 when valid, 2 (the scenario error printed) otherwise.
int validate_scene_file(const std::string& path) {
  try {
    demfdm::dem_config::validate_scene(demfdm::ScenarioTable::from_file(path));
  } catch (const demfdm::ScenarioError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return demfdm::kExitUsageError;
  }
  return demfdm::kExitSuccess;
}

int print_owned_tables() {
  for (const std::string& table : demfdm::dem_config::coupled_table_ownership().owned) {
    std::printf("%s\n", table.c_str());
  }
  return demfdm::kExitSuccess;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"demfdm DEM server: 2D disks, linear contact model"};
  demfdm::protocol::ServerOptions server;
  demfdm::protocol::add_server_options(app, server);
  demfdm::dem_server::StandaloneOptions options;
  std::string validate_path;
  bool print_owned = false;
  CLI::App* validate = app.add_subcommand("validate", "check a standalone scene or a coupled scene's DEM part (exit 0 "
                                                      "valid, 2 invalid)");
  validate->add_option("scene", validate_path, "scene file (TOML)");
  validate->add_flag("--print-owned-tables", print_owned,
                     "print the top-level tables of a coupled scenario the DEM side owns, one a line");
  validate->require_option(1);
  CLI::App* run = app.add_subcommand("run", "run a standalone DEM scene");
  run->add_option("scene", options.scene_path, "scene file (TOML)")->required();
  run->add_option("--out", options.out_dir, "output directory")->required();
  run->add_flag("--quiet", options.quiet, "no progress display");
  run->add_option("--restart", options.restart_path, "continue the loading phase from a run checkpoint (DIR/restart_*.bin)");
  if (auto code = demfdm::protocol::parse_command_line(app, argc, argv)) return *code;
  if (validate->parsed()) return print_owned ? print_owned_tables() : validate_scene_file(validate_path);
  if (!run->parsed()) return demfdm::dem_coupled::serve_coupled(server);
  try {
    return demfdm::dem_server::run_standalone(options) ? demfdm::kExitSuccess : demfdm::kExitRuntimeFailure;
  } catch (const demfdm::ScenarioError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return demfdm::kExitUsageError;
  } catch (const demfdm::dem::TimestepRefusedError& e) {
    std::fprintf(stderr, "scenario error: %s: %s\n", options.scene_path.c_str(), e.what());
    return demfdm::kExitUsageError;
  } catch (const demfdm::InstabilityError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return demfdm::kExitRuntimeFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return demfdm::kExitRuntimeFailure;
  }
}
