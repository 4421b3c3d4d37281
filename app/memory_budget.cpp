// SPDX-License-Identifier: MIT
#include "memory_budget.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

namespace phistar::app {

namespace {
// Peak bytes per grain above the program's own 17 MB, measured 2026-12-20 (maximum resident set,
// 1:3 mixture p = 0.5): `phistar seed` 600 B at N = 35 k, 630 B at 140 k; `phistar run` on one
// rank at Φ ≈ 0.61, 1300 B at 35 k. With a margin (the lists grow as Φ rises):
constexpr double kSeedingPerGrain = 1000.0;
constexpr double kDemPerGrain = 2500.0;
constexpr double kBase = 64e6;  // the program, MPI and HDF5 themselves

std::string gigabytes(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f GB", bytes / 1e9);
  return buf;
}
}  // namespace

MemoryNeed memory_need(const io::Job& job, int ranks) {
  const auto n = static_cast<double>(job.system.composition.total());
  MemoryNeed m;
  m.seeding = static_cast<std::uint64_t>(kBase + kSeedingPerGrain * n);
  // Rank 0 holds the whole seeded state while it scatters it (~70 B a grain), then its share.
  m.share = static_cast<std::uint64_t>(kBase + kDemPerGrain * n / ranks);
  m.dem = m.share + static_cast<std::uint64_t>(70.0 * n);
  return m;
}

std::uint64_t available_memory() {
  std::ifstream in("/proc/meminfo");
  std::string key, unit;
  std::uint64_t kb = 0;
  while (in >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024;
  return 0;
}

void check_seeding_memory(const io::Job& job) {
  const std::uint64_t have = available_memory();
  const std::uint64_t want = memory_need(job, 1).seeding;
  if (have == 0 || want <= have) return;
  throw std::runtime_error(job.file + ": " + std::to_string(job.system.composition.total()) +
                           " grains need about " + gigabytes(static_cast<double>(want)) +
                           " of memory to seed; this machine has " +
                           gigabytes(static_cast<double>(have)) + " available");
}

void check_run_memory(const std::vector<io::Job>& jobs, int ranks_per_sample,
                      const decomposition::Communicator& world) {
  // This rank's peak over the jobs, and the job that sets it (for the message).
  const bool group_root = world.rank() % ranks_per_sample == 0;
  double mine = 0.0;
  std::size_t worst = 0;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    const MemoryNeed m = memory_need(jobs[j], ranks_per_sample);
    const auto need = static_cast<double>(group_root ? m.peak() : m.share);
    if (need > mine) mine = need, worst = j;
  }
  const decomposition::Communicator node = world.node();
  double on_node = 0.0, roots = 0.0;
  for (double x : node.allgather({mine})) on_node += x;
  for (double x : node.allgather({group_root ? 1.0 : 0.0})) roots += x;
  const double have = static_cast<double>(available_memory());
  // Every rank learns every node's verdict: (short?, need, have, ranks, group roots, job) per rank.
  const bool is_short = node.rank() == 0 && have > 0.0 && on_node > have;
  const std::vector<double> all =
      world.allgather({is_short ? 1.0 : 0.0, on_node, have, static_cast<double>(node.size()), roots,
                       static_cast<double>(worst)});
  for (std::size_t r = 0; r < all.size(); r += 6) {
    if (all[r] == 0.0) continue;
    const io::Job& job = jobs[static_cast<std::size_t>(all[r + 5])];
    const auto ranks = static_cast<int>(all[r + 3]), seeding = static_cast<int>(all[r + 4]);
    const MemoryNeed m = memory_need(job, ranks_per_sample);
    throw std::runtime_error(
        job.file + ": " + std::to_string(job.system.composition.total()) + " grains need about " +
        gigabytes(all[r + 1]) + " of memory on the node of rank " + std::to_string(r / 6) + " (" +
        std::to_string(ranks) + " rank" + (ranks > 1 ? "s" : "") + ", " + std::to_string(seeding) +
        " of them seeding: " + gigabytes(static_cast<double>(m.peak())) + " on a seeding rank" +
        (ranks > seeding ? ", " + gigabytes(static_cast<double>(m.share)) + " on each other rank"
                         : std::string()) +
        "); it has " + gigabytes(all[r + 2]) + " available");
  }
}

}  // namespace phistar::app
