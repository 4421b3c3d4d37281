// SPDX-License-Identifier: MIT
// Physical oracles of the event-driven stage (docs/protocol.md §8): conservation in elastic runs,
// no overlap, Carnahan–Starling pressure, LS ending exactly at Φ1, and more collisions for slower
// growth.
#include <gtest/gtest.h>

#include <cmath>

#include "ls/diagnostics.hpp"
#include "ls/event_driven.hpp"
#include "ls/placement.hpp"
#include "ls/seeding.hpp"

using namespace phistar::engine;

namespace {
HardSphereState random_state(std::int64_t n, double p, double phi, std::uint64_t seed) {
  Rng rng(seed, 0);
  HardSphereState s = place_random(binary_composition(n, 3.0, p), phi, rng, 1000000);
  assign_velocities(s, rng);
  return s;
}
}  // namespace

TEST(ElasticDynamics, ConservesEnergyAndMomentum) {
  for (double p : {0.0, 0.5}) {
    // Grow first to a dense fluid, then run elastically at fixed Φ.
    EventDrivenMd grow(random_state(700, p, 0.2, 21), {});
    grow.set_growth_rate(0.05);
    grow.grow_to(0.5);
    EventDrivenMd md(grow.state(), {});
    const double e0 = md.kinetic_energy();
    const Vec3 p0 = md.momentum();
    md.run_collisions(200000);
    const Vec3 p1 = md.momentum();
    EXPECT_NEAR(md.kinetic_energy() / e0, 1.0, 1e-10) << "p=" << p;
    for (int k = 0; k < 3; ++k)
      EXPECT_LT(std::abs(p1[k] - p0[k]), 1e-10 * md.momentum_scale()) << "p=" << p;
    EXPECT_DOUBLE_EQ(md.packing_fraction(), grow.packing_fraction());
    EXPECT_GE(min_gap(md.state()), -1e-10);
  }
}

TEST(ElasticDynamics, CarnahanStarlingAt045) {
  SeedSpec spec;
  spec.composition = binary_composition(1372, 3.0, 0.0);
  spec.placement = PlacementKind::fcc;
  spec.phi0 = 0.45;
  spec.mode = AgitationMode::mix;
  spec.collisions_per_grain = 100;  // Z measured over the second half, after the lattice has melted
  const SeedReport r = run_seeding(spec);
  const double eta = 0.45;
  const double cs = (1 + eta + eta * eta - eta * eta * eta) / std::pow(1 - eta, 3);
  EXPECT_NEAR(r.reduced_pressure / cs, 1.0, 0.015)
      << "Z = " << r.reduced_pressure << ", CS = " << cs;
  EXPECT_GE(min_gap(r.state), -1e-10);
}

TEST(Growth, EndsExactlyAtPhi1WithoutOverlap) {
  struct Case {
    std::int64_t n;
    double p, phi1, gamma;
  };
  for (const Case& c : {Case{700, 0.5, 0.70, 0.004}, Case{500, 0.0, 0.63, 0.02}}) {
    EventDrivenMd md(random_state(c.n, c.p, 0.05, 31), {});
    md.set_growth_rate(c.gamma);
    md.grow_to(c.phi1);
    EXPECT_NEAR(md.packing_fraction(), c.phi1, 1e-12 * c.phi1);
    const HardSphereState s = md.state();
    EXPECT_NEAR(s.packing_fraction(), c.phi1, 1e-12 * c.phi1);
    EXPECT_GE(min_gap(s), -1e-10) << "p=" << c.p << " phi1=" << c.phi1;
    EXPECT_GT(md.counters().collisions, 0u);
  }
}

TEST(Growth, AnyNumberOfSpecies) {
  // Three sizes (1, 1.6, 2.5): per-species grids must find every cross-species neighbour.
  Composition c;
  c.species = {{1.0, 300}, {1.6, 80}, {2.5, 20}};
  Rng rng(71, 0);
  HardSphereState s = place_random(c, 0.05, rng, 1000000);
  assign_velocities(s, rng);
  EventDrivenMd md(s, {});
  md.set_growth_rate(0.02);
  md.grow_to(0.62);
  EXPECT_NEAR(md.packing_fraction(), 0.62, 1e-12);
  EXPECT_GE(min_gap(md.state()), -1e-10);
}

TEST(Growth, JammingBeforePhi1IsReported) {
  // At γ = 0.01 this sample jams near Φ ≈ 0.698 (Z diverges); 0.70 is out of reach and must not
  // hang.
  EventDrivenMd md(random_state(700, 0.5, 0.05, 31), {});
  md.set_growth_rate(0.01);
  try {
    md.grow_to(0.70);
    FAIL() << "reached 0.70";
  } catch (const JammedError& e) {
    EXPECT_GT(e.phi, 0.69);
    EXPECT_LT(e.phi, 0.70);
  }
  EXPECT_GE(min_gap(md.state()), -1e-10);
}

TEST(Growth, SlowerGrowthMeansMoreCollisions) {
  const HardSphereState start = random_state(500, 0.5, 0.05, 41);
  double previous = 0.0;
  for (double gamma : {0.08, 0.02, 0.005}) {
    EventDrivenMd md(start, {});
    md.set_growth_rate(gamma);
    md.grow_to(0.62);
    EXPECT_GT(md.collisions_per_particle(), 1.5 * previous) << "gamma=" << gamma;
    previous = md.collisions_per_particle();
  }
}

TEST(Growth, ThermostatHoldsTemperature) {
  EventDrivenMd md(random_state(500, 0.0, 0.05, 51), {});
  const double e0 = md.kinetic_energy();
  md.set_growth_rate(0.02);
  md.grow_to(0.6);
  EXPECT_GT(md.counters().rescales, 0u);
  EXPECT_NEAR(md.kinetic_energy() / e0, 1.0, EdmdOptions{}.temperature_tolerance + 1e-9);
}

TEST(Growth, SkinDoesNotChangeThePhysics) {
  // The neighbour shells are bookkeeping: two skins must give the same trajectory up to round-off
  // chaos, i.e. the same number of collisions over a short elastic run from the same state.
  const HardSphereState start = random_state(400, 0.5, 0.3, 61);
  EdmdOptions thin, thick;
  thin.skin = 0.1, thick.skin = 0.6;
  EventDrivenMd a(start, thin), b(start, thick);
  a.run_collisions(2000);
  b.run_collisions(2000);
  const auto sa = a.state(), sb = b.state();
  double worst = 0.0;
  for (std::size_t i = 0; i < sa.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      double d = std::abs(sa.position[i][k] - sb.position[i][k]);
      d = std::min(d, sa.box - d);
      worst = std::max(worst, d);
    }
  EXPECT_LT(worst, 1e-6);
}
