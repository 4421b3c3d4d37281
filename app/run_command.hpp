// SPDX-License-Identifier: MIT
/// `phistar run JOB.toml -o OUTDIR` (alone or under `mpirun -np K`): seeding (the serial LS stage,
/// on rank 0), scatter, then the DEM compaction to equilibrium on every rank of MPI_COMM_WORLD;
/// rank 0 writes OUTDIR/sample-KKKK/final.h5 and result.json and prints progress lines and Φ*, z*,
/// the rattler fraction. Collective: every rank calls it (MPI initialised by the caller).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace phistar::app {

/// What `phistar run` was asked.
struct RunRequest {
  std::string job_path, outdir;
  std::optional<std::uint64_t> only_sample;  ///< one sample, and no series.csv
  std::optional<std::int64_t> samples;       ///< M instead of the job's [series] samples
  std::optional<int> ranks_per_sample;       ///< ensemble mode (default: all ranks per sample)
  bool resume = false;     ///< OUTDIR must already hold outputs of a run (else exit 2)
  bool overwrite = false;  ///< clear what earlier runs wrote in OUTDIR first
};

/// Runs sample `only_sample`, or the series k = 0 … M−1 (M from `samples`, else the job's [series]
/// samples) and writes OUTDIR/series.csv (a row per sample, then mean and standard deviation).
/// Samples whose outputs are complete and consistent are kept, not redone, so an interrupted series
/// resumes losing at most the sample in flight. A sample folder of another job stops the run
/// before any work (exit 2), unless `overwrite`. Exit status: 0 all equilibrated; 3 some stopped
/// at the time cap without equilibrium (outputs written, marked so); 2 bad input; 1 other failure.
/// Ensemble mode: with `ranks_per_sample` R (dividing the K ranks), K/R groups run different
/// samples at once, each on its own R ranks — the same results as one after the other, bit for bit.
/// Each sample takes a checkpoint as [output] asks and continues from its latest valid one when
/// rerun (on any number of ranks, bit for bit).
int run_command(const RunRequest& request);

}  // namespace phistar::app
