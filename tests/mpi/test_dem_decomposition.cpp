// SPDX-License-Identifier: MIT
// The DEM stage on exactly 2 ranks, against the same computation on one process:
//  - halo completeness: every pair within the neighbour cutoff is listed, once from each side, on 2
//  ranks (rank
//    grid cut along x, along y, METIS blocks) and on 1 rank (periodic images through the minimum
//    image);
//  - migration: after many steps of moving grains every global id is owned exactly once;
//  - the same forces and global sums, bitwise, for the same configuration, also when computed in
//  two parts
//    around the ghost refresh (the first reading no ghost);
//  - the ghost refresh copies the owners' current positions and velocities, bit for bit;
//  - the same trajectory, bitwise (positions, velocities, cell), over steps that migrate grains.
// Checks are reduced over ranks so that rank 0's report covers both.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <set>

#include "communicator.hpp"
#include "dem/contact_forces.hpp"
#include "dem/dem_system.hpp"
#include "dem/neighbour_list.hpp"
#include "gather.hpp"
#include "ls/seeding.hpp"
#include "metis_partition.hpp"
#include "mpi_domain.hpp"
#include "partition.hpp"

using namespace phistar;
using namespace phistar::engine;
using namespace phistar::engine::dem;
using decomposition::Communicator;

namespace {
/// A dense 1:3 binary state (N = 700, Φ = 0.62), the same on every rank (the seeding stage is
/// deterministic).
const HardSphereState& dense_binary() {
  static const HardSphereState state = [] {
    SeedSpec spec;
    spec.composition = binary_composition(700, 3.0, 0.5);
    spec.phi0 = 0.05, spec.phi1 = 0.62, spec.growth_rate = 0.05;
    return run_seeding(spec).state;
  }();
  return state;
}

struct Layout {
  const char* name;
  std::shared_ptr<const decomposition::Partition> partition;
};

std::vector<Layout> two_rank_layouts() {
  const auto& s = dense_binary();
  const auto blocks = decomposition::block_grid({s.box, s.box, s.box}, 3.3);
  return {{"grid 2x1x1", std::make_shared<decomposition::RankGrid>(std::array<int, 3>{2, 1, 1})},
          {"grid 1x2x1", std::make_shared<decomposition::RankGrid>(std::array<int, 3>{1, 2, 1})},
          {"metis", std::make_shared<decomposition::BlockPartition>(decomposition::metis_partition(
                        blocks, decomposition::block_work(s, blocks), 2))}};
}

/// The seeded state as the DEM stage receives it: everything on rank 0 of `comm`, nothing
/// elsewhere.
HardSphereState on_first_rank(const Communicator& comm) {
  return comm.rank() == 0 ? dense_binary() : HardSphereState{};
}

std::int64_t differ(const void* a, const void* b, std::size_t bytes) {
  return std::memcmp(a, b, bytes) != 0;
}
}  // namespace

TEST(Decomposition, HaloIsCompleteOnTwoRanksAndOne) {
  const auto world = Communicator::world();
  const double skin = 0.3;
  auto layouts = two_rank_layouts();
  layouts.push_back(
      {"one rank", std::make_shared<decomposition::RankGrid>(std::array<int, 3>{1, 1, 1})});
  for (const auto& layout : layouts) {
    const bool single = layout.partition->ranks() == 1;
    const Communicator comm = single ? Communicator::self() : world;
    PeriodicCell cell;
    DemParticles p = particles_from(on_first_rank(comm), cell);
    cell.length = {dense_binary().box, dense_binary().box, dense_binary().box};
    decomposition::MpiDomain domain(comm, layout.partition);
    domain.redistribute(p, cell, 1.5 + skin);  // r_max + skin
    NeighbourList list(skin);
    list.build(p, cell);

    // Brute force over the whole state, which every rank has here.
    PeriodicCell whole_cell;
    const DemParticles all = particles_from(dense_binary(), whole_cell);
    std::int64_t wrong_lists = 0, wrong_owner = 0, listed = 0, expected = 0;
    std::set<std::int64_t> ghost_gids;
    for (std::size_t g = p.owned; g < p.size(); ++g) ghost_gids.insert(p.gid[g]);
    const std::int64_t duplicate_ghosts =
        static_cast<std::int64_t>(p.size() - p.owned - ghost_gids.size());
    std::int64_t ghost_also_owned = 0;
    for (std::size_t i = 0; i < p.owned; ++i) {
      ghost_also_owned += ghost_gids.count(p.gid[i]);
      wrong_owner += layout.partition->owner(p.s[i]) != comm.rank();
      std::vector<std::int64_t> brute, mine;
      for (std::size_t j = 0; j < all.size(); ++j) {
        if (all.gid[j] == p.gid[i]) continue;
        const Vec3 r = cell.separation(p.s[i], all.s[j]);
        const double cut = p.radius[i] + all.radius[j] + skin;
        if (r[0] * r[0] + r[1] * r[1] + r[2] * r[2] < cut * cut) brute.push_back(all.gid[j]);
      }
      for (std::size_t k = list.begin(i); k < list.end(i); ++k)
        mine.push_back(p.gid[list.partner(k)]);
      std::sort(brute.begin(), brute.end());
      wrong_lists += mine != brute;  // the list is already in gid order
      listed += static_cast<std::int64_t>(mine.size()),
          expected += static_cast<std::int64_t>(brute.size());
    }
    SCOPED_TRACE(layout.name);
    EXPECT_EQ(world.sum(static_cast<std::int64_t>(p.owned)),
              (single ? 2 : 1) * static_cast<std::int64_t>(all.size()));
    EXPECT_EQ(world.sum(wrong_owner), 0);
    EXPECT_EQ(world.sum(wrong_lists), 0);
    EXPECT_EQ(world.sum(duplicate_ghosts), 0);
    EXPECT_EQ(world.sum(ghost_also_owned), 0);
    EXPECT_EQ(world.sum(listed), world.sum(expected));
    if (!single) {
      EXPECT_GT(world.sum(static_cast<std::int64_t>(p.size() - p.owned)), 0) << "no ghosts at all";
    }
  }
}

TEST(Decomposition, GhostRefreshCopiesTheOwnersCurrentValues) {
  const auto world = Communicator::world();
  for (const auto& layout : two_rank_layouts()) {
    SCOPED_TRACE(layout.name);
    PeriodicCell cell;
    DemParticles p = particles_from(on_first_rank(world), cell);
    cell.length = {dense_binary().box, dense_binary().box, dense_binary().box};
    decomposition::MpiDomain domain(world, layout.partition);
    domain.redistribute(p, cell, 1.5 + 0.3);
    // New owned values, a function of the gid; after one refresh every ghost must hold its owner's
    // bits.
    const auto moved = [](std::int64_t gid, int a) {
      return 1e-3 * std::sin(1.0 + 0.37 * static_cast<double>(gid) + a);
    };
    for (std::size_t i = 0; i < p.owned; ++i)
      for (int a = 0; a < 3; ++a)
        p.s[i][a] = PeriodicCell::wrap(p.s[i][a] + moved(p.gid[i], a)),
        p.u[i][a] = moved(p.gid[i], a + 3);
    std::vector<double> mine;  // gid, s, u of each owned grain, gathered on every rank
    for (std::size_t i = 0; i < p.owned; ++i) {
      mine.push_back(static_cast<double>(p.gid[i]));
      for (int a = 0; a < 3; ++a) mine.push_back(p.s[i][a]);
      for (int a = 0; a < 3; ++a) mine.push_back(p.u[i][a]);
    }
    const std::vector<double> all = world.allgather(mine);
    std::map<std::int64_t, std::size_t> at;
    for (std::size_t k = 0; k < all.size(); k += 7) at[static_cast<std::int64_t>(all[k])] = k;
    domain.start_refresh(p);
    domain.finish_refresh(p);
    std::int64_t wrong = 0;
    for (std::size_t g = p.owned; g < p.size(); ++g) {
      const std::size_t k = at.at(p.gid[g]);
      wrong +=
          differ(&p.s[g], &all[k + 1], sizeof(Vec3)) + differ(&p.u[g], &all[k + 4], sizeof(Vec3));
    }
    EXPECT_EQ(world.sum(wrong), 0);
    EXPECT_GT(world.sum(static_cast<std::int64_t>(p.size() - p.owned)), 0) << "no ghosts at all";
  }
}

TEST(Decomposition, ForcesAndSumsAreBitwiseTheSameOnOneAndTwoRanks) {
  const auto world = Communicator::world();
  const ContactLaw law{ContactModel::linear, 1e4, 1.0};
  // Reference: the whole configuration in one process, compressed 1 % (every near pair overlaps)
  // and moving.
  PeriodicCell ref_cell;
  DemParticles ref = particles_from(dense_binary(), ref_cell);
  for (double& L : ref_cell.length) L *= 0.99;
  ref_cell.strain_rate = {-1e-3, 2e-3, 0.0};
  NeighbourList ref_list(0.3);
  ref_list.build(ref, ref_cell);
  const GrainSums ref_sums = compute_contact_forces(ref, ref_cell, ref_list, law);
  std::map<std::int64_t, Vec3> ref_force;
  for (std::size_t i = 0; i < ref.owned; ++i) ref_force[ref.gid[i]] = ref.force[i];

  for (const auto& layout : two_rank_layouts()) {
    PeriodicCell cell = ref_cell;
    DemParticles p = particles_from(on_first_rank(world), cell);
    cell = ref_cell;
    decomposition::MpiDomain domain(world, layout.partition);
    domain.redistribute(p, cell, 1.8);
    NeighbourList list(0.3);
    list.build(p, cell);
    GrainSums sums = compute_contact_forces(p, cell, list, law);
    domain.sum(sums.v);
    std::int64_t different = 0;
    for (std::size_t i = 0; i < p.owned; ++i)
      different += differ(&p.force[i], &ref_force.at(p.gid[i]), sizeof(Vec3));
    SCOPED_TRACE(layout.name);
    EXPECT_EQ(world.sum(different), 0) << "grains whose force differs from the one-process force";
    EXPECT_EQ(world.sum(differ(sums.v.data(), ref_sums.v.data(), sizeof(sums.v))), 0)
        << "global sums differ";
    EXPECT_EQ(world.sum(static_cast<std::int64_t>(sums.contacts)),
              static_cast<std::int64_t>(ref_sums.contacts));
  }
}

TEST(Decomposition, ForcesInTwoPartsAroundTheGhostRefreshAreTheSameBitsAndTheFirstReadsNoGhost) {
  // The dynamics compute the pairs of two owned grains while the ghosts' copies travel
  // (ContactForces): here the ghosts hold wrong values during that part (shifted, fast: NaN would
  // be invisible, an apart pair's terms are selected away), so a ghost read there would show in the
  // forces or the sums.
  const auto world = Communicator::world();
  const ContactLaw law{ContactModel::linear, 1e4, 1.0};
  for (const auto& layout : two_rank_layouts()) {
    PeriodicCell cell;
    DemParticles p = particles_from(on_first_rank(world), cell);
    cell.length = {dense_binary().box, dense_binary().box, dense_binary().box};
    for (double& L : cell.length) L *= 0.99;
    cell.strain_rate = {-1e-3, 2e-3, 0.0};
    decomposition::MpiDomain domain(world, layout.partition);
    domain.redistribute(p, cell, 1.8);
    NeighbourList list(0.3, 0.05);
    list.build(p, cell);
    const GrainSums whole = compute_contact_forces(p, cell, list, law);
    const std::vector<Vec3> whole_force(p.force.begin(),
                                        p.force.begin() + static_cast<std::ptrdiff_t>(p.owned));

    const PairSlots& slots = list.active();
    std::int64_t misplaced = 0;
    for (std::size_t q = 0; q < slots.size(); ++q) {
      const bool a_owned = slots.a[q] < p.owned, b_owned = slots.b[q] < p.owned;
      misplaced += q < slots.inner     ? !(a_owned && b_owned)
                   : q < slots.owned_a ? !(a_owned && !b_owned)
                                       : a_owned;
    }
    for (std::size_t g = p.owned; g < p.size(); ++g)
      for (int a = 0; a < 3; ++a) p.s[g][a] = PeriodicCell::wrap(p.s[g][a] + 1e-4), p.u[g][a] = 1e3;
    std::fill(p.force.begin(), p.force.end(), Vec3{0, 0, 0});
    ContactForces parts(p, cell, list, law, SumScales{});
    domain.start_refresh(p);
    parts.owned_pairs();
    domain.finish_refresh(p);
    const GrainSums sums = parts.finish();
    std::int64_t different = 0;
    for (std::size_t i = 0; i < p.owned; ++i)
      different += differ(&p.force[i], &whole_force[i], sizeof(Vec3));
    SCOPED_TRACE(layout.name);
    EXPECT_EQ(world.sum(misplaced), 0)
        << "active slots out of their group (inner, ghost b, ghost a)";
    EXPECT_GT(world.sum(static_cast<std::int64_t>(slots.inner)), 0);
    EXPECT_GT(world.sum(static_cast<std::int64_t>(slots.owned_a - slots.inner)), 0)
        << "no owned–ghost pair";
    EXPECT_EQ(world.sum(different), 0)
        << "grains whose force differs from the one-part computation";
    EXPECT_EQ(world.sum(differ(sums.v.data(), whole.v.data(), sizeof(sums.v))), 0) << "sums differ";
    EXPECT_EQ(sums.contacts, whole.contacts);
    EXPECT_EQ(sums.overflow, whole.overflow);
  }
}

TEST(Decomposition, TrajectoryIsBitwiseTheSameOnOneAndTwoRanksAndEveryGrainOwnedOnce) {
  const auto world = Communicator::world();
  DemOptions options;
  options.initial_velocity_scale = 0.5;  // thermal motion: grains cross rank boundaries
  options.max_strain_rate = 0.05;        // and the cell shrinks fast
  const int steps = 3000;
  DemSystem reference(dense_binary(), options);  // one process
  for (int k = 0; k < steps; ++k) reference.step();
  const EquilibriumCheck ref_check = reference.check();
  const auto& r = reference.particles();
  std::map<std::int64_t, std::size_t> ref_index;
  for (std::size_t i = 0; i < r.owned; ++i) ref_index[r.gid[i]] = i;

  for (const auto& layout : two_rank_layouts()) {
    decomposition::MpiDomain domain(world, layout.partition);
    DemSystem dem(on_first_rank(world), options, domain);
    for (int k = 0; k < steps; ++k) dem.step();
    const EquilibriumCheck c = dem.check();
    const auto& p = dem.particles();
    SCOPED_TRACE(layout.name);
    std::int64_t different = 0;
    for (std::size_t i = 0; i < p.owned; ++i) {
      const std::size_t j = ref_index.at(p.gid[i]);
      different += differ(&p.s[i], &r.s[j], sizeof(Vec3)) + differ(&p.u[i], &r.u[j], sizeof(Vec3)) +
                   differ(&p.force[i], &r.force[j], sizeof(Vec3));
    }
    EXPECT_EQ(world.sum(different), 0) << "grain states that differ from the one-process run";
    EXPECT_EQ(differ(dem.cell().length.data(), reference.cell().length.data(), sizeof(Vec3)), 0);
    EXPECT_EQ(c.rattlers, ref_check.rattlers);
    EXPECT_EQ(c.contacts, ref_check.contacts);
    EXPECT_EQ(differ(&c.max_force, &ref_check.max_force, sizeof(double)), 0);
    EXPECT_EQ(differ(&c.kinetic_per_grain, &ref_check.kinetic_per_grain, sizeof(double)), 0);
    EXPECT_GT(dem.neighbours().builds(), 3u) << "no migration was exercised";
    EXPECT_LT(reference.packing_fraction(), 0.66) << "the cell did not shrink";
    // Every global id owned exactly once.
    const HardSphereState all = decomposition::gather_state(world, dem);
    if (world.rank() == 0) {
      EXPECT_EQ(all.size(), r.owned);
      std::size_t misplaced = 0;
      for (std::size_t i = 0; i < all.size(); ++i)
        misplaced += all.id[i] != static_cast<std::int64_t>(i);
      EXPECT_EQ(misplaced, 0u) << "gathered ids out of gid order";
    }
    EXPECT_EQ(world.sum(static_cast<std::int64_t>(p.owned)), static_cast<std::int64_t>(r.owned));
  }
}

// The static-equilibrium criterion sums each grain's elastic forces over its partners in gid order:
// the same bits whatever rank holds the partners. (500 equal grains grown to Φ = 0.63: a contact
// network within 4000 steps.)
TEST(Decomposition, TheElasticForceCriterionIsTheSameBitsOnOneAndTwoRanks) {
  const auto world = Communicator::world();
  SeedSpec spec;
  spec.composition = binary_composition(500, 1.0, 0.0);
  spec.phi0 = 0.05, spec.phi1 = 0.63, spec.growth_rate = 0.01;
  HardSphereState seed = run_seeding(spec).state;
  DemOptions options;
  options.force_criterion = ForceCriterion::elastic;
  DemSystem reference(seed, options);
  for (int k = 0; k < 4000; ++k) reference.step();
  const EquilibriumCheck ref_check = reference.check();
  EXPECT_GT(ref_check.max_force, 0.0) << ref_check.rattlers << " rattlers";
  if (world.rank() != 0) seed = {};
  for (const auto& layout : two_rank_layouts()) {
    decomposition::MpiDomain domain(world, layout.partition);
    DemSystem dem(seed, options, domain);
    for (int k = 0; k < 4000; ++k) dem.step();
    const EquilibriumCheck c = dem.check();
    SCOPED_TRACE(layout.name);
    EXPECT_EQ(differ(&c.max_force, &ref_check.max_force, sizeof(double)), 0);
  }
}

namespace {
/// Checkpoint / restart at the engine level: 2 ranks run `half` of `steps` steps (a check every
/// 250), save, and the saved state is continued on 2 ranks (grains all handed to rank 0, as from a
/// file) and on one process; both must end bitwise on the uninterrupted one-process run — even
/// though the neighbour lists are rebuilt at other moments. `saved_state` checks that the save
/// caught what the case is about.
void expect_snapshot_continues_bitwise(const DemOptions& options, int steps, int half,
                                       const std::function<void(const DemSnapshot&)>& saved_state) {
  const auto world = Communicator::world();
  DemSystem reference(dense_binary(), options);
  for (int k = 0; k < steps; ++k) {
    reference.step();
    if (k % 250 == 0) reference.check();  // the Φ history is part of the state
  }
  const EquilibriumCheck ref_check = reference.check();
  const auto& r = reference.particles();
  std::map<std::int64_t, std::size_t> ref_index;
  for (std::size_t i = 0; i < r.owned; ++i) ref_index[r.gid[i]] = i;
  auto differences = [&](const DemSystem& dem) {
    const auto& p = dem.particles();
    std::int64_t different = 0;
    for (std::size_t i = 0; i < p.owned; ++i) {
      const std::size_t j = ref_index.at(p.gid[i]);
      different += differ(&p.s[i], &r.s[j], sizeof(Vec3)) + differ(&p.u[i], &r.u[j], sizeof(Vec3)) +
                   differ(&p.force[i], &r.force[j], sizeof(Vec3));
    }
    return different +
           differ(dem.cell().length.data(), reference.cell().length.data(), sizeof(Vec3)) +
           differ(dem.cell().strain_rate.data(), reference.cell().strain_rate.data(), sizeof(Vec3));
  };

  const auto partition = std::make_shared<decomposition::RankGrid>(std::array<int, 3>{1, 1, 2});
  decomposition::MpiDomain domain(world, partition);
  DemSystem first(on_first_rank(world), options, domain);
  for (int k = 0; k < half; ++k) {
    first.step();
    if (k % 250 == 0) first.check();
  }
  DemSnapshot saved = first.snapshot();
  saved_state(saved);
  // All grains to rank 0, as a restart from a file read on one rank would give them.
  std::vector<std::byte> bytes(saved.grains.size() * sizeof(GrainRecord));
  std::memcpy(bytes.data(), saved.grains.data(), bytes.size());
  const auto all = world.gather(bytes);
  DemSnapshot whole = saved;
  whole.grains.resize(all.size() / sizeof(GrainRecord));
  if (!all.empty()) std::memcpy(whole.grains.data(), all.data(), all.size());

  DemSnapshot on_rank0 = whole;
  if (world.rank() != 0) on_rank0.grains.clear();
  decomposition::MpiDomain domain2(
      world, std::make_shared<decomposition::RankGrid>(std::array<int, 3>{2, 1, 1}));
  DemSystem again(on_rank0, options, domain2);
  for (int k = half; k < steps; ++k) {
    again.step();
    if (k % 250 == 0) again.check();
  }
  const EquilibriumCheck c = again.check();
  EXPECT_EQ(world.sum(differences(again)), 0) << "2 ranks → 2 ranks: the continued run differs";
  EXPECT_EQ(c.rattlers, ref_check.rattlers);
  EXPECT_EQ(differ(&c.phi_drift, &ref_check.phi_drift, sizeof(double)), 0);
  EXPECT_EQ(again.steps(), reference.steps());
  EXPECT_EQ(differ(&c.max_force, &ref_check.max_force, sizeof(double)), 0);

  if (world.rank() == 0) {
    DemSystem alone(whole, options);
    for (int k = half; k < steps; ++k) {
      alone.step();
      if (k % 250 == 0) alone.check();
    }
    EXPECT_EQ(differences(alone), 0) << "2 ranks → 1 process: the continued run differs";
    EXPECT_EQ(alone.time(), reference.time());
  }
}
}  // namespace

TEST(Decomposition, ASnapshotContinuesBitwiseOnTwoRanksAndOnOne) {
  DemOptions options;
  options.initial_velocity_scale = 0.5;
  options.max_strain_rate = 0.05;
  // The settling drag switches on at the check of step 250 (a drift window of 0.1 τ, any drift
  // accepted), before the save: the restored systems must know it is on.
  options.settle_damping = 0.5, options.phi_drift_window = 0.1, options.settle_drift = 1.0;
  expect_snapshot_continues_bitwise(options, 2000, 1100, [](const DemSnapshot& saved) {
    EXPECT_GT(saved.settled_since, 0.0) << "the save came before the drag switched on";
  });
}

TEST(Decomposition, ASnapshotTakenOnAStiffnessRampContinuesBitwise) {
  // Stiffness continuation κ/100 → κ/10 → κ with criteria that always hold (the stages follow each
  // other at the checks of steps 250 and 750) and 2 τ ramps: the save at step 1100 falls on the
  // ramp to κ, where κ and dt change every step — a restart must recompute them from the clock
  // alone.
  DemOptions options;
  options.initial_velocity_scale = 0.5;
  options.max_strain_rate = 0.05;
  options.tolerances = {1e9, 1e9, 1e9, 1e9};
  options.phi_drift_window = 0.1;
  options.continuation_start = options.law.level() / 100.0, options.continuation_ramp = 2.0;
  expect_snapshot_continues_bitwise(options, 2000, 1100, [&](const DemSnapshot& saved) {
    EXPECT_EQ(saved.stages.size(), 3u) << "the save came before the last stage began";
    EXPECT_LT(saved.time, saved.stages.back().time + options.continuation_ramp)
        << "the save came after the ramp";
  });
}
