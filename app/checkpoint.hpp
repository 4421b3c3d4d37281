// SPDX-License-Identifier: MIT
/// Checkpoints of a sample's DEM stage: OUTDIR/sample-KKKK/checkpoint-<steps>.h5, the H5MD state
/// plus what a restart needs (reduced positions, forces, masses, and /checkpoint: cell, strain
/// rates, clock, the controller's exact sums, the Φ history, the seeding summary, a checksum).
/// Written collectively by every rank (parallel HDF5, atomically); the two with the most steps are
/// kept, and a checkpoint passed over on restart is renamed
/// *.rejected. A restart reads the latest valid one — each rank its gid block — on any
/// number of ranks, and continues bit for bit. Collective.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "communicator.hpp"
#include "dem/dem_system.hpp"
#include "job.hpp"

namespace phistar::app {

/// What result.json reports of the seeding stage, kept across a restart.
struct SeedSummary {
  double phi1 = 0.0, collisions_per_grain = 0.0, growth_rate = 0.0;
};

struct Restart {
  engine::dem::DemSnapshot snapshot;  ///< this rank's gid block of the grains, and the global state
  SeedSummary seed;
  double wall_seconds = 0.0;  ///< spent on the sample before the checkpoint
  std::string file;
};

/// Writes dir/checkpoint-<steps>.h5 and removes all but the two with the most steps; returns the
/// file's path. Throws std::runtime_error on failure.
std::string write_checkpoint(const std::filesystem::path& dir,
                             const decomposition::Communicator& comm,
                             const engine::dem::DemSystem& dem, const io::Job& job,
                             std::uint64_t sample, const SeedSummary& seed, double wall_seconds);

/// The latest checkpoint in `dir` that reads back whole (checksums), was made by this job (the
/// resolved jobs agree but for name, description, [series], [output], the partition, max_time and
/// progress_interval), this sample, and taken before the job's time cap; each unusable one passed
/// over is reported on rank 0's stderr with why and renamed
/// *.rejected (so it never counts among the two kept), one at or past the cap is passed over with a
/// line on stdout and kept (a rerun with a larger cap continues from it).
std::optional<Restart> find_checkpoint(const std::filesystem::path& dir,
                                       const decomposition::Communicator& comm, const io::Job& job,
                                       std::uint64_t sample);

/// Removes the checkpoints of a finished sample (rank 0).
void remove_checkpoints(const std::filesystem::path& dir);

}  // namespace phistar::app
