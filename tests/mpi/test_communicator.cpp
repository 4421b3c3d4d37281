// SPDX-License-Identifier: MIT
// On exactly 2 ranks: rank 0 parses the job and seeds; the job text and the seeded state reach rank
// 1 bit for bit, and rank 1 resolves the same job from the text (what `phistar run` will rely on
// before the scatter); the nonblocking exchange of the ghost refresh delivers what the collective
// one does, and the started any() of the step's staleness vote answers what the blocking one does,
// with a refresh in flight beside it; the transport defaults are set before MPI_Init unless the
// user set them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>

#include "communicator.hpp"
#include "job.hpp"
#include "ls/seeding.hpp"
#include "support/fixtures.hpp"

using namespace phistar;

TEST(Communicator, TransportDefaultsKeepTheUsersValue) {
  const char* name = "OMPI_MCA_btl_vader_eager_limit";
  const char* at_start = std::getenv(name);
  EXPECT_NE(at_start, nullptr) << "MpiSession sets it before MPI_Init";
  const std::string kept = at_start ? at_start : "";
  setenv(name, "65536", 1);
  decomposition::set_transport_defaults();
  EXPECT_STREQ(std::getenv(name), "65536");  // the user's value wins
  unsetenv(name);
  decomposition::set_transport_defaults();
  EXPECT_STREQ(std::getenv(name), "32768");
  if (at_start) setenv(name, kept.c_str(), 1);
}

TEST(Communicator, JobAndSeedReachEveryRankBitwise) {
  const auto comm = decomposition::Communicator::world();
  std::string text;
  engine::HardSphereState state;
  if (comm.rank() == 0) {
    const io::Job job = io::load_job(phistar::testing::fixture("jobs/binary_300.toml").string());
    text = job.to_toml();
    state = engine::run_seeding(job.seed_spec(0)).state;
  }
  comm.broadcast(text);
  comm.broadcast(state);
  // Every rank recomputes the seed locally to compare (the serial stage is deterministic).
  const io::Job job = io::parse_job(text, "broadcast.toml");
  const engine::HardSphereState local = engine::run_seeding(job.seed_spec(0)).state;
  EXPECT_EQ(state.size(), local.size());
  std::int64_t mismatches = state.size() != local.size();
  for (std::size_t i = 0; i < std::min(state.size(), local.size()); ++i)
    mismatches +=
        std::memcmp(state.position[i].data(), local.position[i].data(), 3 * sizeof(double)) != 0;
  EXPECT_EQ(comm.sum(mismatches), 0);
  EXPECT_EQ(comm.sum(static_cast<std::int64_t>(state.size())), 2 * 300);
}

TEST(Communicator, StartedExchangesDeliverWhatTheBlockingOneDoes) {
  // Uneven counts, a message to oneself and one empty direction per round; several exchanges in
  // flight one after the other through one PendingExchange, each checked against the collective
  // exchange of the same data.
  const auto comm = decomposition::Communicator::world();
  const int me = comm.rank(), ranks = comm.size();
  decomposition::PendingExchange pending;
  for (int round = 0; round < 4; ++round) {
    std::vector<std::size_t> send_offset(ranks + 1, 0);
    std::vector<std::byte> send;
    for (int r = 0; r < ranks; ++r) {
      const std::size_t n = (round + me + r) % 3 == 0 ? 0 : 1000 * (1 + round) + 17 * (me + 2 * r);
      for (std::size_t k = 0; k < n; ++k)
        send.push_back(static_cast<std::byte>((k * 31 + me * 7 + r + round) & 0xff));
      send_offset[r + 1] = send.size();
    }
    std::vector<std::size_t> recv_offset;
    const std::vector<std::byte> expected = comm.exchange(send, send_offset, recv_offset);
    std::vector<std::byte> received(expected.size(), std::byte{0});
    comm.start_exchange(send, send_offset, received, recv_offset, pending);
    while (!pending.test()) {
    }
    pending.finish();  // a no-op once test() said done
    EXPECT_EQ(comm.sum(static_cast<std::int64_t>(received != expected)), 0) << "round " << round;
  }
}

TEST(Communicator, StartedAnyAnswersWhatTheBlockingOneDoesBesideAnExchange) {
  // Every pattern of votes over the ranks (2 ranks: 4 patterns), as DemSystem::step uses it: the
  // vote started, then a point-to-point exchange started and finished, then the vote finished.
  const auto comm = decomposition::Communicator::world();
  const int me = comm.rank(), ranks = comm.size();
  std::vector<std::size_t> offset(ranks + 1);
  for (int r = 0; r <= ranks; ++r) offset[r] = 64 * static_cast<std::size_t>(r);
  std::vector<std::byte> send(offset[ranks], static_cast<std::byte>(me + 1)), recv(offset[ranks]);
  decomposition::PendingExchange vote, refresh;
  for (int pattern = 0; pattern < (1 << ranks); ++pattern) {
    const bool mine = (pattern >> me) & 1;
    int in = mine, out = -1;
    comm.start_any(in, out, vote);
    comm.start_exchange(send, offset, recv, offset, refresh);
    refresh.finish();
    vote.finish();
    EXPECT_EQ(out != 0, pattern != 0) << "pattern " << pattern;
    EXPECT_EQ(out != 0, comm.any(mine)) << "pattern " << pattern;
    for (int r = 0; r < ranks; ++r) EXPECT_EQ(recv[offset[r]], static_cast<std::byte>(r + 1));
  }
}

// Run only by tests/cli/mpi_harness_test.sh (disabled here): a check that fails on rank 1 alone
// must be printed with its rank and make rank 0 report the test as failed elsewhere.
TEST(Harness, DISABLED_FailsOnRankOneOnly) {
  EXPECT_EQ(decomposition::Communicator::world().rank(), 0) << "a deliberate failure on rank 1";
}
