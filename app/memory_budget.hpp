// SPDX-License-Identifier: MIT
/// Memory a job will need, estimated before anything is allocated, so that a job too large for
/// the machine is refused with the estimate instead of dying of std::bad_alloc hours in. The
/// figures per grain are measured peaks with a margin (memory_budget.cpp).
#pragma once

#include <cstdint>

#include "job.hpp"

namespace phistar::app {

struct MemoryNeed {
  std::uint64_t seeding = 0;  ///< the serial seeding stage, on rank 0
  std::uint64_t dem = 0;      ///< the DEM stage, on the busiest rank (rank 0 while it scatters)
  std::uint64_t peak() const { return seeding > dem ? seeding : dem; }
};

/// The estimate for `job` run on `ranks` ranks.
MemoryNeed memory_need(const io::Job& job, int ranks);

/// Bytes this machine can still give (MemAvailable of /proc/meminfo); 0 when unknown.
std::uint64_t available_memory();

/// Throws std::runtime_error, naming the estimate and what is available, when rank 0's need
/// exceeds the memory available here: the seeding alone (`phistar seed`) or its peak over the
/// seeding and the DEM stage on `ranks` ranks (`phistar run`). Rank 0's own need only: other ranks
/// on its node (together up to 2.5 kB a grain when all share it), or other groups' rank 0 seeding
/// at once in ensemble mode, are not counted.
void check_memory(const io::Job& job, int ranks, bool seeding_only);

}  // namespace phistar::app
