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
  m.dem = static_cast<std::uint64_t>(kBase + 70.0 * n + kDemPerGrain * n / ranks);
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

void check_memory(const io::Job& job, int ranks, bool seeding_only) {
  const std::uint64_t have = available_memory();
  const MemoryNeed need = memory_need(job, ranks);
  const std::uint64_t want = seeding_only ? need.seeding : need.peak();
  if (have == 0 || want <= have) return;
  std::string what = "the seeding " + gigabytes(static_cast<double>(need.seeding));
  if (!seeding_only)
    what += ", the DEM stage on " + std::to_string(ranks) + " rank" + (ranks > 1 ? "s " : " ") +
            gigabytes(static_cast<double>(need.dem));
  throw std::runtime_error(job.file + ": " + std::to_string(job.system.composition.total()) +
                           " grains need about " + gigabytes(static_cast<double>(want)) +
                           " of memory on rank 0 (" + what + "); this machine has " +
                           gigabytes(static_cast<double>(have)) + " available");
}

}  // namespace phistar::app
