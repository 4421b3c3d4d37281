// SPDX-License-Identifier: MIT
/// `phistar run JOB.toml -o OUTDIR` (alone or under `mpirun -np K`): seeding (the serial LS stage, on rank 0),
/// scatter, then the DEM compaction to equilibrium on every rank of MPI_COMM_WORLD; rank 0 writes
/// OUTDIR/sample-KKKK/final.h5 and result.json and prints progress lines and Φ*, z*, the rattler fraction.
/// Collective: every rank calls it (MPI initialised by the caller).
#pragma once

#include <cstdint>
#include <string>

namespace phistar::app {

/// Exit status: 0 equilibrated; 3 stopped at the time cap without equilibrium (outputs written, marked so);
/// 2 bad input; 1 other failure.
int run_command(const std::string& job_path, const std::string& outdir, std::uint64_t sample);

}  // namespace phistar::app
