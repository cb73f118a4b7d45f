#pragma once
#include "demfdm/sweep/sweep_plan.hpp"

namespace demfdm::sweep {

// Runs a sweep on MPI_COMM_WORLD (MPI initialised; every rank calls this with the same plan). The world is
// split into pairs of consecutive ranks (2k, 2k+1): in each, rank 2k serves the FDM side and 2k+1 the DEM
// side of the pair's variants, variant i going to pair i mod P, one after another, each over its own MPI
// transport of the pair's communicator, with its output in DIR/<variant>/ (the files of a single run; each
// side's stdout and stderr in fdm.log / dem.log). A variant that fails does not stop the others. Rank 0
// then writes DIR/sweep.csv. Returns, on every rank, the worst exit code of all variants (2 without
// running anything when the world has an odd number of ranks).
int run_sweep(const SweepPlan& plan);

}  // namespace demfdm::sweep
