// SPDX-License-Identifier: MIT
/// Checkpoints of a sample's DEM stage, collectively: OUTDIR/sample-KKKK/checkpoint-<steps>.h5 in
/// the format of io/checkpoint_file.hpp, written by every rank together (parallel HDF5,
/// atomically); the two with the most steps are kept, and a checkpoint passed over on restart is
/// set aside as *.rejected. A restart reads the latest valid one — each rank its gid block — on
/// any number of ranks, and continues bit for bit. Collective.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "checkpoint_file.hpp"
#include "communicator.hpp"
#include "dem/dem_system.hpp"
#include "job.hpp"

namespace phistar::app {

struct Restart {
  io::Checkpoint checkpoint;  ///< this rank's gid block of the grains, and the global state
  std::string file;
};

/// Writes dir/checkpoint-<steps>.h5 and removes all but the two with the most steps; returns the
/// file's path. Throws std::runtime_error on failure.
std::string write_checkpoint(const std::filesystem::path& dir,
                             const decomposition::Communicator& comm,
                             const engine::dem::DemSystem& dem, const io::Job& job,
                             std::uint64_t sample, const io::SeedSummary& seed,
                             double wall_seconds);

/// The latest checkpoint in `dir` that reads back whole (checksums), was made by a job of the same
/// restart identity (io::Job::restart_identity), for this sample, and taken before the job's time
/// cap; each unusable one passed over is reported on rank 0's stderr with why and set aside, one
/// at or past the cap is passed over with a line on stdout and kept (a rerun with a larger cap
/// continues from it).
std::optional<Restart> find_checkpoint(const std::filesystem::path& dir,
                                       const decomposition::Communicator& comm, const io::Job& job,
                                       std::uint64_t sample);

}  // namespace phistar::app
