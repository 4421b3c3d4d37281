// SPDX-License-Identifier: MIT
/// One sample of a series, collectively (docs/protocol.md §2): the serial seeding stage on rank 0
/// and the scatter — or the latest valid checkpoint of the sample —, the DEM compaction to
/// equilibrium with progress lines and checkpoints, then the contact-network statistics and the
/// outputs of the sample's folder, written by every rank together (final.h5) and by rank 0
/// (final.xdmf, result.json).
#pragma once

#include <cstdint>
#include <filesystem>

#include "communicator.hpp"
#include "exit_status.hpp"
#include "job.hpp"
#include "sample_result.hpp"

namespace phistar::app {

struct SampleOutcome {
  ExitStatus status = ExitStatus::ok;  ///< ok (equilibrated), capped, bad_input or failure
  SampleResult result;                 ///< what result.json holds (rank 0)
};

/// Runs sample `sample` of `job` in `dir` (which exists and has room). Collective.
SampleOutcome run_sample(const io::Job& job, const std::filesystem::path& dir, std::uint64_t sample,
                         const decomposition::Communicator& comm);

}  // namespace phistar::app
