// SPDX-License-Identifier: MIT
// The seeding stage end to end: reproducible per (seed, sample), independent samples, target
// collisions met, output in the units of docs/protocol.md §3.
#include <gtest/gtest.h>

#include <cmath>

#include "ls/diagnostics.hpp"
#include "ls/seeding.hpp"

using namespace phistar::engine;

namespace {
SeedSpec small_binary() {
  SeedSpec s;
  s.composition = binary_composition(700, 3.0, 0.5);
  s.phi0 = 0.05;
  s.phi1 = 0.66;
  s.growth_rate = 0.02;
  return s;
}
}  // namespace

TEST(Seeding, ReproducibleAndIndependentSamples) {
  SeedSpec spec = small_binary();
  const SeedReport a = run_seeding(spec), b = run_seeding(spec);
  ASSERT_EQ(a.state.size(), b.state.size());
  for (std::size_t i = 0; i < a.state.size(); ++i)
    ASSERT_EQ(a.state.position[i], b.state.position[i]);
  spec.stream = 1;
  const SeedReport c = run_seeding(spec);
  EXPECT_NE(a.state.position[0], c.state.position[0]);
}

TEST(Seeding, UnitsOfTheProtocol) {
  const SeedReport r = run_seeding(small_binary());
  double dmin = 1e300, dmax = 0.0;
  for (double d : r.state.diameter) dmin = std::min(dmin, d), dmax = std::max(dmax, d);
  EXPECT_DOUBLE_EQ(dmin, 1.0);
  EXPECT_NEAR(dmax, 3.0, 1e-12);
  EXPECT_NEAR(r.state.packing_fraction(), 0.66, 1e-12);
  const auto m = r.state.masses();
  double twice_ke = 0.0;
  for (std::size_t i = 0; i < r.state.size(); ++i)
    for (double v : r.state.velocity[i]) twice_ke += m[i] * v * v;
  EXPECT_NEAR(twice_ke / (3.0 * r.state.size()), 1.0, 1e-12);
  EXPECT_GE(min_gap(r.state), -1e-10);
}

TEST(Seeding, HitsCollisionTarget) {
  SeedSpec spec = small_binary();
  spec.growth_rate = 0.0;
  spec.collisions_per_grain = 300;
  const SeedReport r = run_seeding(spec);
  EXPECT_NEAR(r.collisions_per_particle / 300.0, 1.0, spec.target_tolerance);
  EXPECT_GT(r.growth_rate, 0.0);
  EXPECT_LE(r.iterations, spec.max_iterations);
}

TEST(Seeding, GrowthConstantStartsTheSearchWhereItEnded) {
  // c = γ · target from a finished search as the first guess: its first run is the kept run of that
  // search.
  SeedSpec spec = small_binary();
  spec.growth_rate = 0.0;
  spec.collisions_per_grain = 300;
  spec.first_guess_c = 12.0;  // far off (γ 0.04): the search needs more than one run
  const SeedReport searched = run_seeding(spec);
  ASSERT_GT(searched.iterations, 1);
  spec.first_guess_c = searched.growth_rate * spec.collisions_per_grain;
  const SeedReport direct = run_seeding(spec);
  EXPECT_EQ(direct.iterations, 1);
  EXPECT_EQ(direct.growth_rate, searched.growth_rate);
  EXPECT_EQ(direct.collisions_per_particle, searched.collisions_per_particle);
  ASSERT_EQ(direct.state.size(), searched.state.size());
  for (std::size_t i = 0; i < direct.state.size(); ++i)
    ASSERT_EQ(direct.state.position[i], searched.state.position[i]);
}

TEST(Seeding, MixingAtFixedPhi) {
  SeedSpec spec;
  spec.composition = binary_composition(500, 3.0, 0.0);
  spec.placement = PlacementKind::fcc;
  spec.phi0 = 0.45;
  spec.mode = AgitationMode::mix;
  spec.collisions_per_grain = 20;
  const SeedReport r = run_seeding(spec);
  EXPECT_NEAR(r.packing_fraction, 0.45, 1e-14);
  EXPECT_NEAR(r.collisions_per_particle, 20.0, 0.01);
}

// Equipartition: after a mixing run each species' mean kinetic energy per grain is kT (3/2 each),
// so the large grains' ⟨v²⟩ is the small ones' over the mass ratio, 27 for D = 3d with masses ∝ d³
// and 1 with equal masses. The two laws draw the same random numbers, so only the masses differ.
TEST(Seeding, EquipartitionUnderEitherMassLaw) {
  for (MassLaw law : {MassLaw::volume, MassLaw::equal}) {
    SeedSpec spec;
    spec.composition = binary_composition(2000, 3.0, 0.5);
    spec.phi0 = 0.3;
    spec.mode = AgitationMode::mix;
    spec.collisions_per_grain = 200;
    spec.edmd.masses = law;
    const SeedReport r = run_seeding(spec);
    double v2[2] = {0, 0}, n[2] = {0, 0};
    for (std::size_t i = 0; i < r.state.size(); ++i) {
      const auto s = static_cast<std::size_t>(r.state.species[i]);
      for (double v : r.state.velocity[i]) v2[s] += v * v;
      n[s] += 1;
    }
    const double ratio = (v2[0] / n[0]) / (v2[1] / n[1]);
    const double expected = law == MassLaw::volume ? 27.0 : 1.0;
    // 3·N2 ≈ 220 velocity components for the large grains: ⟨v²⟩ to about √(2/220) ≈ 10 %.
    EXPECT_NEAR(ratio / expected, 1.0, 0.3) << "law " << static_cast<int>(law);
    const auto m = r.state.masses(law);
    double twice_ke = 0.0;
    for (std::size_t i = 0; i < r.state.size(); ++i)
      for (double v : r.state.velocity[i]) twice_ke += m[i] * v * v;
    EXPECT_NEAR(twice_ke / (3.0 * r.state.size()), 1.0, 1e-12);
  }
}
