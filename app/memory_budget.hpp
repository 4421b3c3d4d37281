// SPDX-License-Identifier: MIT
/// Memory a job will need, estimated before anything is allocated, so that a job too large for
/// the machine is refused with the estimate instead of dying of std::bad_alloc hours in. The
/// figures per grain are measured peaks with a margin (memory_budget.cpp).
#pragma once

#include <cstdint>
#include <vector>

#include "communicator.hpp"
#include "job.hpp"

namespace phistar::app {

struct MemoryNeed {
  std::uint64_t seeding = 0;  ///< the serial seeding stage, on rank 0
  std::uint64_t dem = 0;      ///< the DEM stage, on the busiest rank (rank 0 while it scatters)
  std::uint64_t share = 0;    ///< the DEM stage on each of the group's other ranks
  std::uint64_t peak() const { return seeding > dem ? seeding : dem; }
};

/// The estimate for `job` run on `ranks` ranks.
MemoryNeed memory_need(const io::Job& job, int ranks);

/// Bytes this machine can still give (MemAvailable of /proc/meminfo); 0 when unknown.
std::uint64_t available_memory();

/// `phistar seed` (one process): throws std::runtime_error, naming the estimate and what is
/// available, when the seeding would need more memory than this machine has available.
void check_seeding_memory(const io::Job& job);

/// `phistar run`, collective over `world` (groups of `ranks_per_sample` consecutive ranks, each
/// running the jobs one after another): every rank's peak — a group's rank 0 seeds and scatters,
/// the others hold their share of the DEM stage — summed over the ranks of each node, against
/// that node's available memory. Throws std::runtime_error on every rank, with the same message
/// naming the first node that is short, its ranks and the estimate.
void check_run_memory(const std::vector<io::Job>& jobs, int ranks_per_sample,
                      const decomposition::Communicator& world);

}  // namespace phistar::app
