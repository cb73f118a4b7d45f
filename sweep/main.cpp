// demfdm_sweep: a parameter sweep of the coupled unit cell, run by mpirun with an even number of ranks, one
// DEM-FDM pair of ranks per coupled run at a time.
//   mpirun -np N demfdm_sweep DIR/sweep_plan.toml
// The plan (the variants, their folders with scenario.toml and session.token) is written by
// `scripts/demfdm sweep SWEEP.toml --out DIR`, which checks every variant first and draws the plot after.
#include <CLI/CLI.hpp>
#include <mpi.h>

#include <cstdio>

#include "demfdm/core/exit_codes.hpp"
#include "demfdm/common/scenario_error.hpp"
#include "demfdm/protocol/mpi_transport.hpp"
#include "demfdm/protocol/server_command_line.hpp"
#include "demfdm/sweep/run_sweep.hpp"
#include "demfdm/sweep/sweep_plan.hpp"

int main(int argc, char** argv) {
  CLI::App app{"demfdm_sweep: runs the variants of a sweep plan, two MPI ranks (FDM, DEM) per variant"};
  std::string plan_path;
  app.add_option("plan", plan_path, "sweep plan (DIR/sweep_plan.toml, written by scripts/demfdm sweep)")->required();
  if (auto code = demfdm::protocol::parse_command_line(app, argc, argv)) return *code;

  const int rank = demfdm::protocol::ensure_mpi_initialized();
  // Under `mpirun scripts/demfdm sweep`, rank 0 writes the plan and the variants' files before it starts us:
  // no rank reads them before rank 0 is here.
  MPI_Barrier(MPI_COMM_WORLD);
  int code = demfdm::kExitSuccess;
  try {
    // Every rank reads the same plan, so all agree on the variants without exchanging them.
    const auto plan = demfdm::sweep::read_sweep_plan(plan_path);
    code = demfdm::sweep::run_sweep(plan);
  } catch (const demfdm::ScenarioError& e) {
    if (rank == 0) std::fprintf(stderr, "%s\n", e.what());
    code = demfdm::kExitUsageError;
  }
  MPI_Finalize();
  return code;
}
