// SPDX-License-Identifier: MIT
/// Trajectories of the DEM stage: an H5MD 1.1 file of time-dependent elements, one frame every K
/// steps — /particles/all/position {step [T], time [T], value [T][N][3]} and
/// /particles/all/box/edges {step, time, value [T][3]}, /observables/{packing_fraction [T], stress
/// [T][3][3]} (each with its step and time), beside the time-independent /particles/all/{diameter,
/// species, id} and /parameters/job. Written collectively by every rank (parallel HDF5: each rank
/// its gid block of each frame's positions; frames appended by extending chunked datasets), the
/// file opened and closed at each frame so that it is complete between frames.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "h5md_file.hpp"

namespace phistar::io {

struct TrajectoryFrame {
  std::int64_t step = 0;
  double time = 0.0;
  engine::Vec3 edges{0, 0, 0};
  double packing_fraction = 0.0;
  std::array<double, 9> stress{};      ///< row-major, in units of P
  std::vector<engine::Vec3> position;  ///< this process's rows [slice.first_row, …)
};

/// This process's rows of the time-independent per-grain datasets.
struct TrajectoryGrains {
  std::vector<double> diameter;
  std::vector<std::int32_t> species;
  std::vector<std::int64_t> id;
};

/// Creates `path` (atomically) with no frame.
void create_trajectory(const std::string& path, const FileSlice& slice,
                       const TrajectoryGrains& rows, const std::string& job_text);
/// Appends one frame. Collective over the slice's communicator.
void append_trajectory_frame(const std::string& path, const FileSlice& slice,
                             const TrajectoryFrame& frame);
/// Keeps the frames with step ≤ `last_step` (a run resumed from a checkpoint at that step goes on
/// from there) that every dataset holds (a frame cut short by a kill is dropped) and returns how
/// many there are. One process, the serial driver (a metadata-only change: nothing to gain from
/// MPI-IO, and no collective shrink to get wrong); the caller keeps the other ranks away from the
/// file meanwhile. Throws std::runtime_error when the file is not a readable trajectory.
std::uint64_t truncate_trajectory(const std::string& path, std::int64_t last_step);

}  // namespace phistar::io
