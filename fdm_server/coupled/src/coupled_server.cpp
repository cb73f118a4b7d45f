#include "demfdm/fdm_coupled/coupled_server.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "demfdm/core/exit_codes.hpp"
#include "demfdm/core/instability_error.hpp"
#include "demfdm/common/output_dir_lock.hpp"
#include "demfdm/common/scenario_error.hpp"
#include "demfdm/common/stop_signal.hpp"
#include "demfdm/common/version.hpp"
#include "demfdm/fdm_config/fdm_scene.hpp"
#include "demfdm/fdm_coupled/coupled_fdm_side.hpp"
#include "demfdm/fdm_coupled/unit_cell_limits.hpp"
#include "demfdm/protocol/fdm_session.hpp"

namespace demfdm::fdm_coupled {
namespace {

ScenarioTable load_scene(const std::string& path) {
  if (path.empty()) return ScenarioTable::from_string(fdm_config::default_unit_cell_scene_text(), "built-in default scene");
  return ScenarioTable::from_file(path);
}

}  // namespace

int serve_coupled(const protocol::ServerOptions& options) { return serve_coupled_session(options, {}).exit_code; }

CoupledServeResult serve_coupled_session(const protocol::ServerOptions& options,
                                         const protocol::TransportOpener& open_transport) {
  // Read and check everything that can be wrong before connecting: a bad scene is exit 2, not a peer error.
  std::optional<ScenarioTable> root;
  std::optional<fdm_config::UnitCellScene> scene;
  std::optional<OutputDirLock> lock;  // held until the session's files are written
  protocol::FdmSessionOptions session;
  try {
    root.emplace(load_scene(options.scene));
    scene.emplace(fdm_config::read_unit_cell_scene(*root));
    if (!scene->cell.has_column()) {
      throw root->error("cell.column_length", "= 0: a coupled run needs a column (run the untreated cell with `fdm_server run`)");
    }
    if (scene->column.is_continuum()) {
      throw root->error("column.model", "= \"continuum\": the column is in the FDM grid, nothing to couple (run the "
                                        "scene with `fdm_server run`; a coupled run needs column.model = \"dem\")");
    }
    session.token = protocol::read_token(options.token_file);
    if (!options.out_dir.empty()) {
      protocol::ensure_out_dir(options.out_dir);
      lock.emplace(options.out_dir, OutputDirLock::Mode::kShared);
    }
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return {kExitUsageError, std::nullopt};
  } catch (const OutputDirInUse& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return {kExitUsageError, std::nullopt};
  } catch (const protocol::UsageError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return {kExitUsageError, std::nullopt};
  }
  session.software = fmt::format("fdm_server ({})", code_version());
  install_stop_signal_handlers();
  // The side is cheap to make; its model is built in the session, after the handshake (set_up), so that a
  // grid that takes longer to build than the DEM side's I/O timeout keeps the link alive meanwhile.
  std::unique_ptr<CoupledFdmSide> side;
  try {
    side = std::make_unique<CoupledFdmSide>(*scene, &*root,
                                            CoupledFdmSide::Options{options.out_dir, true, options.resume});
  } catch (const protocol::UsageError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return {kExitUsageError, std::nullopt};
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return {kExitRuntimeFailure, std::nullopt};
  }
  const int code = protocol::run_server_session(options, [&](protocol::Channel& channel) {
    side->attach_channel(&channel);
    protocol::drive_fdm_session(channel, *side, session);
  }, open_transport);
  side->attach_channel(nullptr);
  if (code != kExitSuccess) {
    // Keep what was computed: the history is flushed, and the summary says how the run ended.
    try {
      side->finish(protocol::ShutdownReason::kFailureElsewhere);
    } catch (const std::exception&) {
    }
  }
  return {code, side->written_summary()};
}

int validate_scene(const std::string& path) {
  try {
    const auto root = ScenarioTable::from_file(path);
    if (!root.contains("cell") && !root.contains("fdm")) {
      std::fprintf(stderr, "scenario error: %s: missing required key 'cell' (a coupled unit-cell scene) or 'fdm' (a "
                   "standalone FDM scene)\n", path.c_str());
      return kExitUsageError;
    }
    if (root.contains("cell")) {
      check_unit_cell_limits(root, fdm_config::read_unit_cell_scene(root));
    } else {
      (void)fdm_config::read_fdm_scene(root);
    }
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitUsageError;
  } catch (const std::invalid_argument& e) {
    // A standalone scene's model checks (engine) that the reader's ranges do not cover.
    std::fprintf(stderr, "scenario error: %s: %s\n", path.c_str(), e.what());
    return kExitUsageError;
  }
  return kExitSuccess;
}

int print_owned_tables() {
  for (const auto name : fdm_config::unit_cell_owned_tables()) std::printf("%.*s\n", static_cast<int>(name.size()), name.data());
  return std::fflush(stdout) == 0 ? kExitSuccess : kExitRuntimeFailure;
}

bool is_unit_cell_scene(const std::string& path) {
  try {
    return ScenarioTable::from_file(path).contains("cell");
  } catch (const ScenarioError&) {
    return false;
  }
}

int run_untreated_cell(const std::string& path, const std::string& out_dir, double time_step, bool quiet) {
  try {
    auto root = load_scene(path);
    fdm_config::UnitCellScene scene = fdm_config::read_unit_cell_scene(root);
    // No column; its width b stays: the untreated grid has the treated one's lines, and a column-only footing
    // is b wide. A continuum column stays: it is part of the grid.
    if (!scene.column.is_continuum()) {
      scene.cell.column_length = 0.0;
      scene.cell.area_ratio = 0.0;
    }
    protocol::ensure_out_dir(out_dir);
    const OutputDirLock lock(out_dir, OutputDirLock::Mode::kExclusive);
    install_stop_signal_handlers();
    CoupledFdmSide side(scene, &root, CoupledFdmSide::Options{out_dir, !quiet});
    side.run_alone(time_step);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitUsageError;
  } catch (const protocol::UsageError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitUsageError;
  } catch (const OutputDirInUse& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitUsageError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitRuntimeFailure;
  }
  return kExitSuccess;
}

}  // namespace demfdm::fdm_coupled
