#include "demfdm/sweep/run_sweep.hpp"

#include <fmt/format.h>
#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <vector>

#include "demfdm/core/exit_codes.hpp"
#include "demfdm/dem_coupled/coupled_dem_side.hpp"
#include "demfdm/fdm_coupled/coupled_server.hpp"
#include "demfdm/protocol/mpi_transport.hpp"
#include "demfdm/sweep/redirected_output.hpp"
#include "demfdm/sweep/variant_outcome.hpp"

namespace demfdm::sweep {
namespace {

enum class Role { kFdm, kDem };

// One variant, this rank's side of it, as `dem_server|fdm_server --scene DIR/<v>/scenario.toml --out DIR/<v>
// --token-file DIR/<v>/session.token --io-timeout S` would run it, over the pair's transport for `session`.
VariantOutcome run_variant(const SweepPlan& plan, std::size_t index, Role role, MPI_Comm pair, int session) {
  const std::filesystem::path dir = plan.variant_dir(index);
  protocol::ServerOptions options;
  options.scene = (dir / "scenario.toml").string();
  options.token_file = (dir / "session.token").string();
  options.out_dir = dir.string();
  options.io_timeout_seconds = plan.io_timeout_seconds;
  const auto open_transport = [&]() -> std::unique_ptr<protocol::Transport> {
    return protocol::open_mpi_pair_transport(pair, session);
  };
  VariantOutcome outcome;
  const auto started = std::chrono::steady_clock::now();
  int code = kExitRuntimeFailure;
  try {
    RedirectedOutput log((dir / (role == Role::kFdm ? "fdm.log" : "dem.log")).string());
    try {
      if (role == Role::kFdm) {
        auto result = fdm_coupled::serve_coupled_session(options, open_transport);
        code = result.exit_code;
        outcome.summary = std::move(result.summary);
      } else {
        code = dem_coupled::serve_coupled(options, open_transport);
      }
    } catch (const std::exception& e) {
      // What the servers let through (e.g. a side that could not be set up) ends this variant only.
      std::fprintf(stderr, "error: %s\n", e.what());
      code = kExitRuntimeFailure;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "demfdm_sweep: variant %s: %s\n", plan.variants[index].name.c_str(), e.what());
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (role == Role::kFdm) {
    outcome.ran_fdm = true;
    outcome.fdm_exit = code;
    outcome.wall_time = seconds;
  } else {
    outcome.ran_dem = true;
    outcome.dem_exit = code;
  }
  std::fprintf(stderr, "demfdm_sweep: variant %s: %s side exit %d after %.1f s\n", plan.variants[index].name.c_str(),
               role == Role::kFdm ? "FDM" : "DEM", code, seconds);
  std::fflush(stderr);
  return outcome;
}

}  // namespace

int run_sweep(const SweepPlan& plan) {
  int rank = 0, size = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size < 2 || size % 2 != 0) {
    if (rank == 0) {
      std::fprintf(stderr, "error: a sweep runs pairs of ranks (FDM, DEM): start it with an even number of ranks "
                           "(mpirun -np 2, 4, ...), not %d\n", size);
    }
    return kExitUsageError;
  }
  const int pairs = size / 2;
  const int pair_index = rank / 2;
  const Role role = rank % 2 == 0 ? Role::kFdm : Role::kDem;
  // One communicator per pair for the whole sweep, freed only at the end (see open_mpi_pair_transport).
  MPI_Comm pair = MPI_COMM_NULL;
  MPI_Comm_split(MPI_COMM_WORLD, pair_index, rank % 2, &pair);

  const std::size_t n = plan.variants.size();
  std::vector<double> mine(n * VariantOutcome::kFields);
  for (std::size_t i = 0; i < n; ++i) {
    const auto record = VariantOutcome{}.pack();
    std::copy(record.begin(), record.end(), mine.begin() + static_cast<std::ptrdiff_t>(i * VariantOutcome::kFields));
  }
  int session = 0;
  for (std::size_t i = static_cast<std::size_t>(pair_index); i < n; i += static_cast<std::size_t>(pairs)) {
    const auto record = run_variant(plan, i, role, pair, session++).pack();
    std::copy(record.begin(), record.end(), mine.begin() + static_cast<std::ptrdiff_t>(i * VariantOutcome::kFields));
  }

  std::vector<double> all(rank == 0 ? mine.size() * static_cast<std::size_t>(size) : 0);
  MPI_Gather(mine.data(), static_cast<int>(mine.size()), MPI_DOUBLE, all.data(), static_cast<int>(mine.size()),
             MPI_DOUBLE, 0, MPI_COMM_WORLD);
  int worst = kExitSuccess;
  if (rank == 0) {
    std::vector<VariantOutcome> outcomes(n);
    for (int r = 0; r < size; ++r) {
      for (std::size_t i = 0; i < n; ++i) {
        std::array<double, VariantOutcome::kFields> record{};
        const auto* from = all.data() + (static_cast<std::size_t>(r) * n + i) * VariantOutcome::kFields;
        std::copy(from, from + VariantOutcome::kFields, record.begin());
        outcomes[i].merge(record);
      }
    }
    for (const auto& o : outcomes) worst = std::max(worst, o.exit_code());
    const std::string table = (std::filesystem::path(plan.out_dir) / "sweep.csv").string();
    try {
      write_sweep_table(plan, outcomes, table);
      std::fprintf(stderr, "demfdm_sweep: %zu variant(s) on %d pair(s): %s\n", n, pairs, table.c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      worst = std::max(worst, static_cast<int>(kExitRuntimeFailure));
    }
  }
  MPI_Bcast(&worst, 1, MPI_INT, 0, MPI_COMM_WORLD);
  MPI_Comm_free(&pair);
  return worst;
}

}  // namespace demfdm::sweep
