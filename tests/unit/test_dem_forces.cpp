// SPDX-License-Identifier: MIT
// DEM neighbour lists and contact forces: lists complete against brute force (binary 1:3 mixture),
// staleness detection, the active pairs (every contact stays active as grains move; forces the same
// bits as over the whole list; the carried displacement bounds never below the exact maxima; the
// per-grain sums' block layout, and the vector and portable forms of those sums the same bits),
// Newton's third law, and the analytic FCC crystal: 12 contacts of force f = k_n h per grain and a
// contact pressure P = 2√2 f / (d − h)², i.e. f = P (d − h)² / (2√2).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <set>
#include <vector>

#include "dem/contact_forces.hpp"
#include "dem/exact_sum.hpp"
#include "dem/grain_forces.hpp"
#include "dem/neighbour_list.hpp"
#include "ls/placement.hpp"
#include "ls/seeding.hpp"

using namespace phistar::engine;
using namespace phistar::engine::dem;

namespace {
HardSphereState dense_binary() {
  SeedSpec spec;
  spec.composition = binary_composition(700, 3.0, 0.5);
  spec.phi0 = 0.05, spec.phi1 = 0.62, spec.growth_rate = 0.05;
  return run_seeding(spec).state;
}
}  // namespace

// add_scaled (one conversion per term at the quantum 2⁻ᵉ) must give the integer Σ trunc(x·2ᵉ) ·
// 2⁶⁴⁻ᵉ — whatever the order, the split into calls and the count — for quanta from 2⁷ to 2⁻⁶⁴;
// terms beyond 2⁵⁵ quanta (or NaN) are counted, not summed silently. SumScales leaves 2⁸ × the
// previous total of headroom.
TEST(ExactSum, ScaledSumsAreExactIntegersOfTheTruncatedTerms) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), spread(-12.0, 0.0);
  for (int e : {kScaledMinExponent, 0, 30, 46, kScaledMaxExponent}) {
    for (std::size_t n : {1u, 127u, 129u, 3000u}) {
      const double top = std::ldexp(1.0, kScaledBits - e);  // the range: 2⁵⁵ quanta
      std::vector<double> x(n);
      for (double& v : x) v = 0.999 * top * unit(rng) * std::pow(2.0, spread(rng));
      FixedPoint reference = 0;
      for (double v : x)
        reference += static_cast<FixedPoint>(static_cast<std::int64_t>(v * std::ldexp(1.0, e))) *
                     (static_cast<FixedPoint>(1) << (kScaledMaxExponent - e));
      FixedPoint whole = 0, pieces = 0, reversed = 0;
      std::uint64_t over = 0;
      add_scaled(x.data(), n, e, whole, over);
      for (std::size_t k0 = 0; k0 < n; k0 += 50)
        add_scaled(x.data() + k0, std::min<std::size_t>(50, n - k0), e, pieces, over);
      std::vector<double> back(x.rbegin(), x.rend());
      add_scaled(back.data(), n, e, reversed, over);
      EXPECT_EQ(over, 0u);
      EXPECT_TRUE(whole == reference && pieces == reference && reversed == reference)
          << "e = " << e << ", n = " << n;
    }
  }
  std::vector<double> bad = {1.0, std::nan(""), 2.0, std::ldexp(1.0, kScaledBits - 30),
                             -std::ldexp(1.0, kScaledBits - 30)};
  FixedPoint sum = 0;
  std::uint64_t over = 0;
  add_scaled(bad.data(), bad.size(), 30, sum, over);
  EXPECT_EQ(over, 3u);
  // Scales: a previous stress total R gives a quantum in which 2⁸ R is still in range, and not much
  // coarser.
  for (double R : {1e-9, 1.0, 3.7e4, 1e12}) {
    GrainSums previous;
    previous.v[GrainSums::kStress] = to_fixed(R);
    previous.v[GrainSums::kStiffness] = to_fixed(R);
    previous.v[GrainSums::kViscosity + 2] = to_fixed(R);
    const SumScales s = SumScales::from(previous);
    for (int e : {s.stress, s.stiffness, s.viscosity}) {
      EXPECT_LT(256.0 * R * std::ldexp(1.0, e), std::ldexp(1.0, kScaledBits)) << R;
      if (e < kScaledMaxExponent) {  // (2⁻⁶⁴ is the finest quantum)
        EXPECT_GE(256.0 * R * std::ldexp(1.0, e), std::ldexp(1.0, kScaledBits - 2)) << R;
      }
    }
  }
  EXPECT_EQ(SumScales::from(GrainSums{}).stress,
            kScaledMaxExponent);  // no contacts yet: the finest quantum
}

// The sums are modular (unsigned 128-bit arithmetic), so a partial sum beyond the range — here a
// block of 128 terms near 2⁵⁵ quanta of 2⁷, whose product by the unit is ≈ 2¹³³ — wraps without
// undefined behaviour, and a total back in range comes out exact, whatever the order. (With a
// signed sum this is the overflow that UBSan reports.)
TEST(ExactSum, PartialSumsBeyondTheRangeWrapAndCancelExactly) {
  const double big = 0.9 * std::ldexp(1.0, kScaledBits - kScaledMinExponent);
  std::vector<double> up(128, big), down(128, -big);
  const std::vector<double> small = {1.5, -0.25};
  FixedPoint sum = 0, reversed = 0;
  std::uint64_t over = 0;
  add_scaled(up.data(), up.size(), kScaledMinExponent, sum, over);
  add_scaled(down.data(), down.size(), kScaledMinExponent, sum, over);
  for (double x : small) sum += to_fixed(x);
  for (double x : small) reversed += to_fixed(x);
  add_scaled(down.data(), down.size(), kScaledMinExponent, reversed, over);
  add_scaled(up.data(), up.size(), kScaledMinExponent, reversed, over);
  EXPECT_EQ(over, 0u);
  EXPECT_EQ(from_fixed(sum), 1.25);
  EXPECT_TRUE(sum == reversed);
  FixedPoint negative = to_fixed(-3.0);
  EXPECT_EQ(from_fixed(negative), -3.0);
  negative += to_fixed(3.0);
  EXPECT_TRUE(negative == 0);
}

TEST(NeighbourList, CompleteAndSortedByGid) {
  PeriodicCell cell;
  DemParticles p = particles_from(dense_binary(), cell);
  const double skin = 0.3;
  NeighbourList list(skin);
  list.build(p, cell);
  std::size_t expected_pairs = 0;
  for (std::size_t i = 0; i < p.owned; ++i) {
    std::set<std::int64_t> brute, listed;
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (j == i) continue;
      const Vec3 r = cell.separation(p.s[i], p.s[j]);
      const double cut = p.radius[i] + p.radius[j] + skin;
      if (r[0] * r[0] + r[1] * r[1] + r[2] * r[2] < cut * cut) brute.insert(p.gid[j]);
    }
    std::int64_t previous = -1;
    for (std::size_t k = list.begin(i); k < list.end(i); ++k) {
      const std::int64_t g = p.gid[list.partner(k)];
      EXPECT_GT(g, previous) << "partners of " << i << " not in gid order";
      previous = g;
      listed.insert(g);
    }
    ASSERT_EQ(listed, brute) << "grain " << i << " (species " << p.species[i] << ")";
    expected_pairs += brute.size();
  }
  EXPECT_EQ(list.pairs(), expected_pairs);  // every pair once per side
}

TEST(NeighbourList, StaleAfterMotionOrStrain) {
  PeriodicCell cell;
  DemParticles p = particles_from(dense_binary(), cell);
  NeighbourList list(0.3);
  list.build(p, cell);
  EXPECT_FALSE(list.stale(p, cell));
  p.s[5][0] = PeriodicCell::wrap(p.s[5][0] + 0.1 / cell.length[0]);  // 0.1 d < skin / 2
  EXPECT_FALSE(list.stale(p, cell));
  p.s[5][0] = PeriodicCell::wrap(p.s[5][0] + 0.1 / cell.length[0]);  // 0.2 d > skin / 2
  EXPECT_TRUE(list.stale(p, cell));
  list.build(p, cell);
  cell.length[2] *= 1.04;  // 4 % strain on the 3.3-long large–large cutoff: 0.13 < skin
  EXPECT_FALSE(list.stale(p, cell));
  cell.length[2] *= 1.06;  // 10 % in all: 0.34 > skin
  EXPECT_TRUE(list.stale(p, cell));
}

// The force kernel runs over the active pairs (gap below active_skin at their last sort, re-sorted
// when motion could close a gap): as grains and cell move, every touching pair must stay active,
// and the forces and exact sums must be the very bits of the kernel over the whole list.
TEST(NeighbourList, ActivePairsKeepEveryContactAndGiveTheWholeListsForces) {
  PeriodicCell cell;
  DemParticles p = particles_from(dense_binary(), cell);
  for (double& L : cell.length) L *= 0.99;
  for (std::size_t i = 0; i < p.owned; ++i)
    for (int a = 0; a < 3; ++a) p.u[i][a] = 0.01 * std::sin(2.0 + 5.0 * static_cast<double>(i) + a);
  cell.strain_rate = {-1e-3, 5e-4, 0.0};
  NeighbourList list(0.3, 0.04), whole(0.3);
  list.build(p, cell);
  const ContactLaw law{ContactModel::linear, 1e4, 1.0};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> kick(-0.003, 0.003);
  std::size_t resorts = 0, builds = 0, checked = 0;
  for (int step = 0; step < 120; ++step) {
    for (std::size_t i = 0; i < p.owned; ++i)
      for (int a = 0; a < 3; ++a)
        p.s[i][a] = PeriodicCell::wrap(p.s[i][a] + kick(rng) / cell.length[a]);
    cell.length[step % 3] *= 1.0 - 2e-4;
    // The one-pass test (the dynamics' path) decides as the two separate calls do.
    const NeighbourList::Excursions moved = list.excursions(p, cell);
    ASSERT_EQ(moved.stale, list.stale(p, cell)) << "step " << step;
    if (moved.stale)
      list.build(p, cell), ++builds;
    else {
      NeighbourList separate = list;
      const bool resorted = list.refresh_active(p, cell, moved);
      ASSERT_EQ(resorted, separate.refresh_active(p, cell)) << "step " << step;
      resorts += resorted;
    }
    const PairSlots& act = list.active();
    ASSERT_LT(act.entry.size(), list.pairs());
    for (std::size_t i = 0; i < p.owned; ++i) {
      std::set<std::uint32_t> active_partners;
      for (std::size_t k = act.offset[i]; k < act.offset[i + 1]; ++k) {
        const std::uint32_t q = act.entry[k] & ~PairSlots::kSideB;
        active_partners.insert(act.a[q] == i ? act.b[q] : act.a[q]);
      }
      for (std::size_t k = list.begin(i); k < list.end(i); ++k) {
        const std::uint32_t j = list.partner(k);
        const Vec3 l = cell.separation(p.s[i], p.s[j]);
        if (std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]) < p.radius[i] + p.radius[j]) {
          ASSERT_TRUE(active_partners.count(j))
              << "step " << step << ": touching pair " << i << ", " << j << " inactive";
          ++checked;
        }
      }
    }
    if (step % 10 == 0) {
      whole.build(p, cell);
      const GrainSums a = compute_contact_forces(p, cell, list, law);
      const std::vector<Vec3> fa = p.force;
      const GrainSums b = compute_contact_forces(p, cell, whole, law);
      EXPECT_TRUE(fa == p.force) << "step " << step;
      EXPECT_TRUE(a.v == b.v) << "step " << step;
      EXPECT_EQ(a.contacts, b.contacts);
    }
  }
  EXPECT_GT(resorts, 3u);  // the re-sort was exercised, not only the builds
  EXPECT_GT(checked, 120 * p.owned);
  std::printf("active pairs: %zu builds, %zu re-sorts\n", builds, resorts);
}

// The dynamics skip the lists' displacement pass while carried bounds prove both tests passed
// (NeighbourList::bounded): a bound must never be below the exact maximum, so that every decision
// is unchanged.
TEST(NeighbourList, DisplacementBoundsNeverUnderestimateAndSkipMostPasses) {
  PeriodicCell cell;
  DemParticles p = particles_from(dense_binary(), cell);
  NeighbourList list(0.3, 0.05);
  list.build(p, cell);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> kick(-4e-4, 4e-4);
  std::size_t skipped = 0, measured = 0, resorts = 0, builds = 0;
  for (int step = 0; step < 3000; ++step) {
    const std::vector<Vec3> before = p.s;
    for (std::size_t i = 0; i < p.owned;
         ++i)  // a random walk, and every fifth grain drifting along x
      for (int a = 0; a < 3; ++a)
        p.s[i][a] = PeriodicCell::wrap(
            p.s[i][a] + (kick(rng) + (a == 0 && i % 5 == 0 ? 2e-4 : 0.0)) / cell.length[a]);
    double growth = 1.0, longest = 0.0, fastest = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double factor = 1.0 + (step % 7 == 0 ? -2e-5 : 1e-5) * (a + 1);
      cell.length[a] *= factor;
      growth = std::max(growth, factor), longest = std::max(longest, cell.length[a]);
    }
    for (std::size_t i = 0; i < p.owned; ++i) {
      double d2 = 0.0;
      for (int a = 0; a < 3; ++a) {
        const double d = PeriodicCell::image(p.s[i][a] - before[i][a]) * cell.length[a];
        d2 += d * d;
      }
      fastest = std::max(fastest, std::sqrt(d2));
    }
    list.advance_bounds(fastest * (1.0 + 1e-9) + 1e-15 * longest, growth);  // as DemSystem::step
    const NeighbourList::Excursions exact = list.excursions(p, cell);
    if (const auto b = list.bounded(p, cell)) {
      ++skipped;
      ASSERT_FALSE(exact.stale) << "step " << step;
      ASSERT_LE(exact.owned_build2, b->owned_build2) << "step " << step;
      ASSERT_LE(exact.owned_active2, b->owned_active2) << "step " << step;
      NeighbourList a = list, c = list;  // the re-sort decision from the bound is the exact one
      ASSERT_EQ(a.refresh_active(p, cell, *b), c.refresh_active(p, cell, exact)) << "step " << step;
      ASSERT_EQ(list.resort_certain(p, cell, *b), list.resort_certain(p, cell, exact))
          << "step " << step;
      resorts += list.refresh_active(p, cell, *b);
    } else {
      ++measured;
      list.reset_bounds(exact);
      if (exact.stale)
        list.build(p, cell), ++builds;
      else
        resorts += list.refresh_active(p, cell, exact);
    }
  }
  EXPECT_GT(builds, 0u);
  EXPECT_GT(resorts, 3u);
  EXPECT_GT(skipped, 4 * measured) << "the bounds should spare most passes";
  std::printf(
      "displacement bounds: %zu steps skipped the pass, %zu measured (%zu builds, %zu re-sorts)\n",
      skipped, measured, builds, resorts);
}

// The per-grain sums read the active entries through blocks of kBlockGrains grains
// (PairSlots::block_entry): each owned grain in exactly one block, its entries in its own
// (partner-gid) order, the zero slot where it has fewer than its block's longest; grains sorted by
// entry count only within windows of kSortWindow storage positions, so a block never joins grains
// from two windows (a global sort swept the pair forces out of cache at large N).
TEST(NeighbourList, BlockLayoutHoldsEachGrainsEntriesOnceWithinItsWindow) {
  const HardSphereState fcc =
      place_fcc(binary_composition(4000, 3.0, 0.0), std::numbers::pi / (3.0 * std::numbers::sqrt2));
  PeriodicCell cell;
  DemParticles p = particles_from(fcc, cell);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> radius(0.48, 0.515);  // 0–12 touching neighbours per grain
  for (double& r : p.radius) r = radius(rng);
  NeighbourList list(0.2, 0.01);
  list.build(p, cell);
  const PairSlots& act = list.active();
  constexpr std::size_t G = PairSlots::kBlockGrains, W = PairSlots::kSortWindow;
  ASSERT_GT(p.owned, 3 * W);  // several windows
  ASSERT_EQ(act.block_grain.size(), act.block_length.size() * G);
  const auto count = [&](std::uint32_t i) { return act.offset[i + 1] - act.offset[i]; };
  std::vector<int> seen(p.owned, 0);
  std::set<std::size_t> counts;
  std::size_t at = 0, padding = 0;
  for (std::size_t block = 0; block < act.block_length.size(); ++block) {
    std::size_t longest = 0, window = ~std::size_t{0};
    for (std::size_t g = 0; g < G; ++g) {
      const std::uint32_t i = act.block_grain[G * block + g];
      if (i == PairSlots::kNoGrain) {
        ASSERT_EQ(block + 1, act.block_length.size()) << "padding grains only in the last block";
        continue;
      }
      ASSERT_LT(i, p.owned);
      ++seen[i], counts.insert(count(i)), longest = std::max(longest, count(i));
      if (window == ~std::size_t{0}) window = i / W;
      EXPECT_EQ(i / W, window) << "block " << block << " joins two windows";
    }
    ASSERT_EQ(act.block_length[block], longest) << "block " << block;
    for (std::size_t j = 0; j < longest; ++j, at += G)
      for (std::size_t g = 0; g < G; ++g) {
        const std::uint32_t i = act.block_grain[G * block + g];
        const bool has = i != PairSlots::kNoGrain && j < count(i);
        ASSERT_EQ(act.block_entry[at + g],
                  has ? act.entry[act.offset[i] + j] : static_cast<std::uint32_t>(act.size()))
            << "block " << block << ", row " << j << ", lane " << g;
        padding += !has;
      }
  }
  EXPECT_EQ(at, act.block_entry.size());
  for (std::size_t i = 0; i < p.owned; ++i) ASSERT_EQ(seen[i], 1) << "grain " << i;
  EXPECT_GT(counts.size(), 5u);               // the counts do vary, so the sort has work to do
  EXPECT_LT(padding, act.entry.size() / 10);  // sorted within windows: blocks of about equal lists
  std::printf("block layout: %zu entries, %zu padding slots, %zu distinct counts\n",
              act.entry.size(), padding, counts.size());
}

// The per-grain sums over the block layout, vector (AVX-512 where built so) and portable, must both
// be each grain's +0 + Σ side·f over its active entries in list order, bit for bit — with forces of
// mixed signs and magnitudes, exact zeros of either sign among them, so that the order of the
// additions shows.
TEST(GrainForces, BothFormsAreTheEntryOrderSums) {
  PeriodicCell cell;
  DemParticles p = particles_from(dense_binary(), cell);
  for (double& L : cell.length) L *= 0.99;
  NeighbourList list(0.3);
  list.build(p, cell);
  const PairSlots& slots = list.active();
  PairForces f;
  f.resize(slots.size());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-30, 10), kind(0, 9);
  for (auto* c : {&f.x, &f.y, &f.z})
    for (std::size_t q = 0; q < slots.size(); ++q) {
      const int k = kind(rng);
      (*c)[q] = k == 0 ? 0.0 : k == 1 ? -0.0 : std::ldexp(mantissa(rng), exponent(rng));
    }
  DemParticles vector = p, portable = p;
  sum_grain_forces(slots, f, vector);
  sum_grain_forces_portable(slots, f, portable);
  std::size_t entries = 0, different = 0;
  for (std::size_t i = 0; i < p.owned; ++i) {
    Vec3 total{0.0, 0.0, 0.0};
    for (std::size_t k = slots.offset[i]; k < slots.offset[i + 1]; ++k, ++entries) {
      const std::uint32_t e = slots.entry[k], q = e & ~PairSlots::kSideB;
      const double side = (e & PairSlots::kSideB) ? 1.0 : -1.0;
      total[0] += side * f.x[q], total[1] += side * f.y[q], total[2] += side * f.z[q];
    }
    for (int a = 0; a < 3; ++a)
      different += std::signbit(total[a]) != std::signbit(vector.force[i][a]) ||
                   total[a] != vector.force[i][a] ||
                   std::signbit(total[a]) != std::signbit(portable.force[i][a]) ||
                   total[a] != portable.force[i][a];
  }
  EXPECT_EQ(different, 0u);
  EXPECT_GT(entries, 4 * p.owned);
}

TEST(ContactForces, NewtonsThirdLaw) {
  PeriodicCell cell;
  DemParticles p = particles_from(dense_binary(), cell);
  for (double& L : cell.length) L *= 0.99;  // compress: every near pair now overlaps
  NeighbourList list(0.3);
  list.build(p, cell);
  const GrainSums sums =
      compute_contact_forces(p, cell, list, ContactLaw{ContactModel::linear, 1e4, 1.0});
  EXPECT_GT(sums.contacts, p.owned);
  const Eigen::Matrix3d stress = sums.stress(cell.volume());
  Vec3 total{0, 0, 0};
  double scale = 0.0;
  for (const Vec3& f : p.force)
    for (int a = 0; a < 3; ++a) total[a] += f[a], scale += std::abs(f[a]);
  for (double t : total) EXPECT_LT(std::abs(t), 1e-12 * scale);
  EXPECT_NEAR(stress(0, 1), stress(1, 0), 1e-12 * stress.trace());  // symmetric
}

// The dynamics' forces come from the vectorised kernel, the reported ones (pair_force: statistics,
// outputs) from the scalar instantiation of the same code: each grain's force must be, bit for bit,
// the gid-ordered sum of −f n over its touching partners, with f from pair_force — for both laws,
// clipped or not, with velocities and a strain rate so that the dashpots act.
TEST(ContactForces, VectorisedForcesAreTheSumsOfTheReportedPairForces) {
  for (const ContactLaw law : {ContactLaw{ContactModel::linear, 1e4, 1.0, true},
                               ContactLaw{ContactModel::linear, 1e4, 0.5, false},
                               ContactLaw{ContactModel::hertz, 1e4, 1.0, true},
                               ContactLaw{ContactModel::hertz, 1e4, 1.0, false}}) {
    PeriodicCell cell;
    DemParticles p = particles_from(dense_binary(), cell);
    for (double& L : cell.length) L *= 0.99;
    cell.strain_rate = {-2e-3, 1e-3, 5e-4};
    for (std::size_t i = 0; i < p.owned; ++i)
      for (int a = 0; a < 3; ++a)
        p.u[i][a] = 0.01 * std::sin(1.0 + 3.0 * static_cast<double>(i) + a);
    NeighbourList list(0.3);
    list.build(p, cell);
    const GrainSums sums = compute_contact_forces(p, cell, list, law);
    std::size_t touching = 0, different = 0;
    for (std::size_t i = 0; i < p.owned; ++i) {
      Vec3 total{0.0, 0.0, 0.0};
      for (std::size_t k = list.begin(i); k < list.end(i); ++k) {
        const std::uint32_t j = list.partner(k);
        const Vec3 l = cell.separation(p.s[i], p.s[j]);
        const double dist = std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
        if (dist >= p.radius[i] + p.radius[j]) continue;
        ++touching;
        const double f = pair_force(p, cell, law, static_cast<std::uint32_t>(i), j),
                     inv = 1.0 / dist;
        for (int a = 0; a < 3; ++a) total[a] += -(f * (l[a] * inv));
      }
      different += total != p.force[i];
    }
    EXPECT_EQ(different, 0u) << "grains whose force is not the sum of their pair forces";
    EXPECT_EQ(touching, sums.contacts);
    EXPECT_GT(touching, p.owned);
  }
}

TEST(ContactForces, FccCrystalUnderPressure) {
  const double h = 1e-4;  // overlap
  const HardSphereState fcc =
      place_fcc(binary_composition(500, 3.0, 0.0), std::numbers::pi / (3.0 * std::numbers::sqrt2));
  PeriodicCell cell;
  DemParticles p = particles_from(fcc, cell);
  for (double& L : cell.length) L *= (1.0 - h);  // nearest-neighbour distance d − h (d = 1)
  for (double& r : p.radius) r = 0.5;
  for (auto& u : p.u) u = {0, 0, 0};
  NeighbourList list(0.2);
  list.build(p, cell);
  for (const ContactLaw& law :
       {ContactLaw{ContactModel::linear, 1e4, 1.0}, ContactLaw{ContactModel::hertz, 2e3, 1.0}}) {
    const GrainSums sums = compute_contact_forces(p, cell, list, law);
    EXPECT_EQ(sums.contacts, 12 * p.owned);
    const Eigen::Matrix3d stress = sums.stress(cell.volume());
    const double f =
        law.model() == ContactModel::linear ? 1e4 * h : law.stiffness() / 3.0 * std::pow(h, 1.5);
    const double pressure = 2.0 * std::numbers::sqrt2 * f / ((1.0 - h) * (1.0 - h));
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(stress(a, a) / pressure, 1.0, 1e-9);
      for (int b = 0; b < 3; ++b) {
        if (a != b) {
          EXPECT_LT(std::abs(stress(a, b)), 1e-9 * pressure);
        }
      }
    }
    double worst = 0.0;
    for (std::size_t i = 0; i < p.owned; ++i)
      worst = std::max(
          {worst, std::abs(p.force[i][0]), std::abs(p.force[i][1]), std::abs(p.force[i][2])});
    EXPECT_LT(worst, 1e-9 * f);  // every grain balanced by symmetry
  }
}

// The kernel sums each block of pairs' terms as integers in its loop and counts the pairs with a
// term beyond its group's range. In an FCC crystal every touching pair has three stress terms of
// magnitude ≈ f d / 2 (two diagonal, one off-diagonal; the others are exactly 0): at the finest
// stress quantum every touching pair is counted, and the other groups' sums, at their own quanta,
// are those of the run without overflow (the groups do not mix). The kinetic stress Σ m u⊗u: each
// grain's term truncated to the kinetic group's quantum, the very integer add_scaled gives for the
// same column; at a quantum too fine for the terms, every grain with such a term is counted and the
// contact sums are those of the run in range.
TEST(ContactForces, KineticSumsAreScaledSumsAndTheirOverflowIsCounted) {
  const HardSphereState fcc =
      place_fcc(binary_composition(500, 3.0, 0.0), std::numbers::pi / (3.0 * std::numbers::sqrt2));
  PeriodicCell cell;
  DemParticles p = particles_from(fcc, cell);
  for (double& L : cell.length) L *= (1.0 - 1e-4);
  for (double& r : p.radius) r = 0.5;
  for (std::size_t i = 0; i < p.owned; ++i)
    for (int a = 0; a < 3; ++a) p.u[i][a] = std::sin(1.0 + 3.0 * static_cast<double>(i) + 2.0 * a);
  NeighbourList list(0.2);
  list.build(p, cell);
  const ContactLaw law{ContactModel::linear, 1e4, 1.0};
  const SumScales fitted = SumScales::from(compute_contact_forces(p, cell, list, law));
  const GrainSums in_range = compute_contact_forces(p, cell, list, law, fitted);
  ASSERT_EQ(in_range.overflow, 0u);
  const int ab[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
  std::vector<bool> beyond(
      p.owned, false);  // grains with a term of at least 2⁵⁵ quanta of 2⁻⁶⁴: |m u_a u_b| ≥ 2⁻⁹
  std::uint64_t terms_beyond = 0;
  for (int c = 0; c < 6; ++c) {
    std::vector<double> column;
    for (std::size_t i = 0; i < p.owned; ++i)
      column.push_back(p.mass[i] * p.u[i][ab[c][0]] * p.u[i][ab[c][1]]);
    for (std::size_t i = 0; i < p.owned; ++i)
      if (std::abs(column[i]) >= std::ldexp(1.0, -9)) beyond[i] = true, ++terms_beyond;
    FixedPoint reference = 0;
    std::uint64_t over = 0;
    add_scaled(column.data(), column.size(), fitted.kinetic, reference, over);
    EXPECT_EQ(over, 0u);
    EXPECT_TRUE(in_range.v[GrainSums::kKinetic + c] == reference) << c;
  }
  SumScales fine = fitted;
  fine.kinetic = kScaledMaxExponent;  // m u² ~ 1 at 2⁶⁴ quanta ≫ 2⁵⁵
  const GrainSums counted = compute_contact_forces(p, cell, list, law, fine);
  const auto grains_beyond =
      static_cast<std::uint64_t>(std::count(beyond.begin(), beyond.end(), true));
  EXPECT_GT(terms_beyond, 5u * p.owned);
  EXPECT_GT(grains_beyond, p.owned / 2);
  EXPECT_EQ(counted.overflow, grains_beyond);
  for (int c = 0; c < 6; ++c)
    EXPECT_TRUE(counted.v[GrainSums::kStress + c] == in_range.v[GrainSums::kStress + c]) << c;
}

TEST(ContactForces, OutOfRangeTermsAreCountedAndTheOtherSumsUnchanged) {
  const double h = 1e-4;
  const HardSphereState fcc =
      place_fcc(binary_composition(500, 3.0, 0.0), std::numbers::pi / (3.0 * std::numbers::sqrt2));
  PeriodicCell cell;
  DemParticles p = particles_from(fcc, cell);
  for (double& L : cell.length) L *= (1.0 - h);
  for (double& r : p.radius) r = 0.5;
  // Slow relative motion: the dashpots change each force by < 1 % (at 1e−3 d/τ some Hertz pairs'
  // forces cancel).
  for (std::size_t i = 0; i < p.owned; ++i)
    for (int a = 0; a < 3; ++a) p.u[i][a] = 1e-5 * std::sin(2.0 + 5.0 * static_cast<double>(i) + a);
  NeighbourList list(0.2);
  list.build(p, cell);
  for (const ContactLaw& law :
       {ContactLaw{ContactModel::linear, 1e4, 1.0}, ContactLaw{ContactModel::hertz, 2e3, 1.0}}) {
    SCOPED_TRACE(law.model() == ContactModel::linear
                     ? "linear"
                     : "Hertz");  // (Hertz: NaN kn, cn for apart pairs)
    const GrainSums first = compute_contact_forces(p, cell, list, law);
    const SumScales fitted = SumScales::from(first);
    const GrainSums in_range = compute_contact_forces(p, cell, list, law, fitted);
    EXPECT_EQ(in_range.overflow, 0u);
    SumScales fine = fitted;
    fine.stress = kScaledMaxExponent;  // f d / 2 · 2⁶⁴ ≫ 2⁵⁵
    const GrainSums counted = compute_contact_forces(p, cell, list, law, fine);
    EXPECT_EQ(counted.overflow,
              6u * p.owned);  // 6 pairs per grain, each with 3 non-zero stress terms
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(counted.v[GrainSums::kStiffness + c], in_range.v[GrainSums::kStiffness + c]) << c;
      EXPECT_EQ(counted.v[GrainSums::kViscosity + c], in_range.v[GrainSums::kViscosity + c]) << c;
    }
    EXPECT_NE(in_range.v[GrainSums::kViscosity], 0);
    EXPECT_EQ(counted.contacts, in_range.contacts);
  }
}
