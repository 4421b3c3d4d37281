// SPDX-License-Identifier: MIT
// The decomposition's plain-data parts, serially (no MPI): the rank grid and its choice, the METIS
// block partition, the ghost-rank choice against a brute-force oracle, and the gid blocks of the
// collective outputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <set>
#include <vector>

#include "gid_blocks.hpp"
#include "metis_partition.hpp"
#include "partition.hpp"

using namespace phistar;
using decomposition::BlockPartition;
using decomposition::GidBlock;
using decomposition::RankGrid;
using engine::Vec3;

namespace {

/// Periodic distance from x to [a, b) in [0, 1), written independently of partition.cpp: the least
/// |x − y| over y in the interval and its images.
double gap(double x, double a, double b) {
  double best = INFINITY;
  for (int image = -1; image <= 1; ++image) {
    const double y = std::clamp(x + image, a, b);
    best = std::min(best, std::abs(x + image - y));
  }
  return best;
}

/// Every rank but `self` owning a box within h of s along each axis: the oracle of ghost_ranks.
std::vector<int> brute_ghost_ranks(const std::vector<std::array<Vec3, 2>>& boxes,
                                   const std::vector<int>& owner, const Vec3& s, const Vec3& h,
                                   int self) {
  std::set<int> out;
  for (std::size_t b = 0; b < boxes.size(); ++b) {
    bool near = true;
    for (int k = 0; k < 3; ++k) near = near && gap(s[k], boxes[b][0][k], boxes[b][1][k]) <= h[k];
    if (near && owner[b] != self) out.insert(owner[b]);
  }
  return {out.begin(), out.end()};
}

Vec3 random_point(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return {u(rng), u(rng), u(rng)};
}

}  // namespace

TEST(RankGrid, ChoosesTheLeastCutAreaThenTheMostEvenGrid) {
  const Vec3 cube{10, 10, 10};
  EXPECT_EQ(RankGrid::dims_for(1, cube), (std::array<int, 3>{1, 1, 1}));
  EXPECT_EQ(RankGrid::dims_for(2, cube), (std::array<int, 3>{1, 1, 2}));
  EXPECT_EQ(RankGrid::dims_for(4, cube), (std::array<int, 3>{1, 2, 2}));
  EXPECT_EQ(RankGrid::dims_for(8, cube), (std::array<int, 3>{2, 2, 2}));
  // A long cell is cut across its length: 4 slabs of area 1 (4 planes) beat 2×2 cuts (4 planes
  // of area 4 each).
  EXPECT_EQ(RankGrid::dims_for(4, {1, 1, 16}), (std::array<int, 3>{1, 1, 4}));
  EXPECT_EQ(RankGrid::dims_for(3, {16, 1, 1}), (std::array<int, 3>{3, 1, 1}));
  // A prime count has one grid per axis: along the longest.
  EXPECT_EQ(RankGrid::dims_for(7, {2, 3, 5}), (std::array<int, 3>{1, 1, 7}));
}

TEST(RankGrid, OwnerIsTheSlabIndexAndCutsAreChecked) {
  const RankGrid uniform({2, 3, 4});
  EXPECT_EQ(uniform.ranks(), 24);
  std::mt19937_64 rng(5);
  for (int t = 0; t < 1000; ++t) {
    const Vec3 s = random_point(rng);
    const int i = static_cast<int>(s[0] * 2), j = static_cast<int>(s[1] * 3),
              k = static_cast<int>(s[2] * 4);
    EXPECT_EQ(uniform.owner(s), (i * 3 + j) * 4 + k);
  }
  const RankGrid uneven({std::vector<double>{0, 0.25, 1}, {0, 1}, {0, 0.5, 0.75, 1}});
  EXPECT_EQ(uneven.ranks(), 6);
  EXPECT_EQ(uneven.owner({0.1, 0.5, 0.1}), 0);
  EXPECT_EQ(uneven.owner({0.25, 0.5, 0.6}), 4);  // a cut belongs to the slab above it
  EXPECT_EQ(uneven.owner({0.99, 0.0, 0.99}), 5);
  EXPECT_THROW(RankGrid({std::vector<double>{0, 0.6, 0.5, 1}, {0, 1}, {0, 1}}),
               std::invalid_argument);
  EXPECT_THROW(RankGrid({std::vector<double>{0.1, 1}, {0, 1}, {0, 1}}), std::invalid_argument);
  EXPECT_THROW(RankGrid(std::array<int, 3>{0, 1, 1}), std::invalid_argument);
}

TEST(RankGrid, GhostRanksAreEveryOtherRankWithinTheHaloAlongEachAxis) {
  const RankGrid grid({std::vector<double>{0, 0.3, 0.55, 1}, {0, 0.5, 1}, {0, 1}});
  std::vector<std::array<Vec3, 2>> boxes;
  std::vector<int> owner;
  const auto& c = grid.cuts();
  for (std::size_t a = 0; a + 1 < c[0].size(); ++a)
    for (std::size_t b = 0; b + 1 < c[1].size(); ++b)
      for (std::size_t z = 0; z + 1 < c[2].size(); ++z) {
        boxes.push_back(
            {Vec3{c[0][a], c[1][b], c[2][z]}, Vec3{c[0][a + 1], c[1][b + 1], c[2][z + 1]}});
        owner.push_back(static_cast<int>(owner.size()));
      }
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> halo(0.0, 0.3);
  std::vector<int> got;
  int with_ghosts = 0;
  for (int t = 0; t < 4000; ++t) {
    const Vec3 s = random_point(rng), h{halo(rng), halo(rng), halo(rng)};
    const int self = grid.owner(s);
    grid.ghost_ranks(s, h, self, got);
    EXPECT_EQ(got, brute_ghost_ranks(boxes, owner, s, h, self)) << t;
    EXPECT_TRUE(std::is_sorted(got.begin(), got.end()));
    with_ghosts += !got.empty();
  }
  EXPECT_GT(with_ghosts, 1000);  // the oracle was exercised on both answers
  EXPECT_LT(with_ghosts, 4000);
}

TEST(BlockPartition, GhostRanksMatchTheBruteForceOverBlocks) {
  const std::array<int, 3> blocks{4, 3, 5};
  std::vector<int> owner(60);
  std::mt19937_64 rng(3);
  for (auto& o : owner) o = static_cast<int>(rng() % 4);
  const BlockPartition part(blocks, owner, 4);
  std::vector<std::array<Vec3, 2>> boxes;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 3; ++b)
      for (int z = 0; z < 5; ++z)
        boxes.push_back(
            {Vec3{a / 4.0, b / 3.0, z / 5.0}, Vec3{(a + 1) / 4.0, (b + 1) / 3.0, (z + 1) / 5.0}});
  std::uniform_real_distribution<double> halo(0.0, 0.2);
  std::vector<int> got;
  for (int t = 0; t < 4000; ++t) {
    const Vec3 s = random_point(rng), h{halo(rng), halo(rng), halo(rng)};
    const int self = part.owner(s);
    const int block = (static_cast<int>(s[0] * 4) * 3 + static_cast<int>(s[1] * 3)) * 5 +
                      static_cast<int>(s[2] * 5);
    EXPECT_EQ(self, owner[static_cast<std::size_t>(block)]);
    part.ghost_ranks(s, h, self, got);
    EXPECT_EQ(got, brute_ghost_ranks(boxes, owner, s, h, self)) << t;
  }
  EXPECT_THROW(BlockPartition(blocks, std::vector<int>(59, 0), 4), std::invalid_argument);
  EXPECT_THROW(BlockPartition(blocks, std::vector<int>(60, 4), 4), std::invalid_argument);
}

TEST(MetisPartition, BalancesTheWorkDeterministicallyAndUsesEveryRank) {
  const std::array<int, 3> blocks = decomposition::block_grid({20, 20, 10}, 2.5);
  EXPECT_EQ(blocks, (std::array<int, 3>{8, 8, 4}));
  EXPECT_EQ(decomposition::block_grid({1000, 1, 3}, 2.5), (std::array<int, 3>{32, 1, 1}));
  // Uneven work: a dense slab of large grains (weight 1 + 9) in a field of small ones (1 + 1).
  engine::HardSphereState state;
  state.box = 20.0;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 20.0);
  for (int i = 0; i < 3000; ++i) {
    const double x = u(rng);
    state.position.push_back({x, u(rng), u(rng) / 2.0});
    state.diameter.push_back(x < 5.0 ? 3.0 : 1.0);
  }
  const auto work = decomposition::block_work(state, blocks);
  std::int64_t total = 0, expected = 0;
  for (auto w : work) total += w;
  for (double d : state.diameter) expected += 1 + std::llround(d * d);
  EXPECT_EQ(total, expected);
  for (int ranks : {2, 3, 4}) {
    const BlockPartition a = decomposition::metis_partition(blocks, work, ranks);
    const BlockPartition b = decomposition::metis_partition(blocks, work, ranks);
    EXPECT_EQ(a.owners(), b.owners()) << "METIS with a fixed seed is deterministic";
    std::vector<std::int64_t> per_rank(static_cast<std::size_t>(ranks), 0);
    for (std::size_t k = 0; k < work.size(); ++k)
      per_rank[static_cast<std::size_t>(a.owners()[k])] += work[k];
    const double mean = static_cast<double>(total) / ranks;
    const std::int64_t heaviest_block = *std::max_element(work.begin(), work.end());
    for (auto w : per_rank) {
      EXPECT_GT(w, 0) << ranks << " ranks: one got no work";
      EXPECT_LE(static_cast<double>(w), 1.03 * mean + heaviest_block) << ranks << " ranks";
    }
  }
  EXPECT_THROW(decomposition::metis_partition({1, 1, 2}, {1, 1}, 3), std::invalid_argument);
}

TEST(GidBlocks, TileTheGidsInRankOrderAndOwnerFindsTheBlock) {
  for (std::uint64_t total : {0ull, 1ull, 7ull, 1000ull, 1000003ull})
    for (int ranks : {1, 2, 3, 7, 16}) {
      std::uint64_t next = 0;
      for (int r = 0; r < ranks; ++r) {
        const GidBlock b = GidBlock::of_rank(r, ranks, total);
        EXPECT_EQ(b.first, next) << total << " " << ranks << " " << r;
        EXPECT_EQ(b.total, total);
        EXPECT_LE(b.count, total / ranks + 1);  // as even as can be
        EXPECT_GE(b.count, total / ranks);
        for (std::uint64_t g : {b.first, b.first + b.count / 2, b.first + b.count - 1}) {
          if (b.count > 0) {
            EXPECT_EQ(GidBlock::owner(static_cast<std::int64_t>(g), total, ranks), r);
          }
        }
        next += b.count;
      }
      EXPECT_EQ(next, total);
    }
}
