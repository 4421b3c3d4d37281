// SPDX-License-Identifier: MIT
/// `phistar run JOB.toml -o OUTDIR`: seeding (LS stage) then DEM compaction to equilibrium, one sample, on one
/// process for now (the MPI decomposition of issue #3 is not in yet). Writes OUTDIR/sample-KKKK/final.h5 and
/// result.json and prints Φ*, z* and the rattler fraction.
#pragma once

#include <cstdint>
#include <string>

namespace phistar::app {

/// Exit status: 0 equilibrated; 3 stopped at the time cap without equilibrium (outputs written, marked so);
/// 2 bad input; 1 other failure.
int run_command(const std::string& job_path, const std::string& outdir, std::uint64_t sample);

}  // namespace phistar::app
