// SPDX-License-Identifier: MIT
/// `phistar seed JOB.toml -o OUT.h5`: placement + agitation (the serial LS stage) and the H5MD
/// state file. `phistar check JOB.toml`: validation only; prints the resolved job.
#pragma once

#include <cstdint>
#include <string>

#include "job.hpp"
#include "ls/seeding.hpp"

namespace phistar::app {

/// Runs the seeding stage of `job`, with a progress line every progress_seconds of a long phase; on
/// an error traced to a job key prints it in the job-file format and returns 2; a collision target
/// missed under [agitation] target_miss = "fail" returns 1; else returns 0 with `out` filled.
int seed_stage(const io::Job& job, std::uint64_t sample, engine::SeedReport& out);
/// Prints the summary lines of a seeding run.
void print_seed_summary(const io::Job& job, const engine::SeedReport& r);

/// Returns the process exit status: 0 done, 2 bad input (job, output path), 1 any other failure.
int seed_command(const std::string& job_path, const std::string& output, std::uint64_t sample);
int check_command(const std::string& job_path);

}  // namespace phistar::app
