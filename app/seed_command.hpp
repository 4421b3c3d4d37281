// SPDX-License-Identifier: MIT
/// `phistar seed JOB.toml -o OUT.h5`: placement + agitation (the serial LS stage) and the H5MD state file.
/// `phistar check JOB.toml`: validation only; prints the resolved job.
#pragma once

#include <cstdint>
#include <string>

namespace phistar::app {

/// Returns the process exit status: 0 done, 2 bad input (job, output path), 1 any other failure.
int seed_command(const std::string& job_path, const std::string& output, std::uint64_t sample);
int check_command(const std::string& job_path);

}  // namespace phistar::app
