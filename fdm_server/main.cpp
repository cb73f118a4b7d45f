// fdm_server: the FDM (continuum) side of demfdm. `fdm_server run SCENE.toml --out DIR` runs a standalone
// scene; the coupled server mode (no subcommand) is added separately.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "demfdm/common/exit_codes.hpp"
#include "demfdm/common/instability_error.hpp"
#include "demfdm/common/scenario_error.hpp"
#include "demfdm/fdm_server/run_standalone.hpp"

int main(int argc, char** argv) {
  CLI::App app{"demfdm FDM server: explicit Lagrangian plane-strain continuum"};
  demfdm::fdm_server::StandaloneOptions options;
  CLI::App* run = app.add_subcommand("run", "run a standalone FDM scene");
  run->add_option("scene", options.scene_path, "scene file (TOML)")->required();
  run->add_option("--out", options.out_dir, "output directory")->required();
  run->add_flag("--quiet", options.quiet, "no progress display");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? demfdm::kExitSuccess : demfdm::kExitUsageError;
  }
  if (!run->parsed()) {
    std::fputs(app.help().c_str(), stderr);
    return demfdm::kExitUsageError;
  }
  try {
    demfdm::fdm_server::run_standalone(options);
  } catch (const demfdm::ScenarioError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return demfdm::kExitUsageError;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "scenario error: %s: %s\n", options.scene_path.c_str(), e.what());
    return demfdm::kExitUsageError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fdm_server: %s\n", e.what());
    return demfdm::kExitRuntimeFailure;
  }
  return demfdm::kExitSuccess;
}
