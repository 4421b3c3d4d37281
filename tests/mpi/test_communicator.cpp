// SPDX-License-Identifier: MIT
// On exactly 2 ranks: rank 0 parses the job and seeds; the job text and the seeded state reach rank 1 bit for
// bit, and rank 1 resolves the same job from the text (what `phistar run` will rely on before the scatter).
#include <gtest/gtest.h>

#include <cstring>

#include "communicator.hpp"
#include "job.hpp"
#include "ls/seeding.hpp"

using namespace phistar;

namespace {
const char* kJob = R"(
[job]
seed = 3
[system]
n = 300
large_fraction = 0.5
[placement]
phi = 0.05
[agitation]
phi = 0.55
growth_rate = 0.05
)";
}

TEST(Communicator, HasTwoRanks) { EXPECT_EQ(decomposition::Communicator::world().size(), 2); }

TEST(Communicator, JobAndSeedReachEveryRankBitwise) {
  const auto comm = decomposition::Communicator::world();
  std::string text;
  engine::HardSphereState state;
  if (comm.rank() == 0) {
    const io::Job job = io::parse_job(kJob, "inline.toml");
    text = job.to_toml();
    state = engine::run_seeding(job.seed_spec(0)).state;
  }
  comm.broadcast(text);
  comm.broadcast(state);
  // Every rank recomputes the seed locally to compare (the serial stage is deterministic).
  const io::Job job = io::parse_job(text, "broadcast.toml");
  const engine::HardSphereState local = engine::run_seeding(job.seed_spec(0)).state;
  ASSERT_EQ(state.size(), local.size());
  std::int64_t mismatches = 0;
  for (std::size_t i = 0; i < state.size(); ++i)
    mismatches += std::memcmp(state.position[i].data(), local.position[i].data(), 3 * sizeof(double)) != 0;
  EXPECT_EQ(comm.sum(mismatches), 0);
  EXPECT_EQ(comm.sum(static_cast<std::int64_t>(state.size())), 2 * 300);
}
