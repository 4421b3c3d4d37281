// SPDX-License-Identifier: MIT
// Placement oracles: FCC has 12 equidistant neighbours; RSA reaches Φ0 without overlap and refuses
// Φ0 it cannot reach; velocities have zero momentum and kT = 1.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ls/diagnostics.hpp"
#include "ls/placement.hpp"

using namespace phistar::engine;

TEST(Fcc, TwelveEquidistantNeighbours) {
  const Composition c = binary_composition(1372, 3.0, 0.0);
  const HardSphereState s = place_fcc(c, 0.45);
  ASSERT_EQ(s.size(), 1372u);
  EXPECT_NEAR(s.packing_fraction(), 0.45, 1e-14);
  const double a = s.box / 7.0, nn = a / std::numbers::sqrt2;
  for (std::size_t i : {0ul, 1ul, 500ul, 1371ul}) {
    const auto d = neighbour_distances(s, i, 1.2 * nn);
    ASSERT_EQ(d.size(), 12u) << "grain " << i;
    for (double r : d) EXPECT_NEAR(r, nn, 1e-12 * nn);
  }
  // Next shell at a, well separated from the first.
  EXPECT_EQ(neighbour_distances(s, 0, 1.01 * a).size(), 18u);
}

TEST(Fcc, ContactAtMaximumDensity) {
  const double phi_max = std::numbers::pi / (3.0 * std::numbers::sqrt2);
  const HardSphereState s = place_fcc(binary_composition(500, 3.0, 0.0), phi_max);
  EXPECT_NEAR(min_gap(s), 0.0, 1e-12);
}

TEST(Fcc, RejectsWrongCountAndMixtures) {
  EXPECT_THROW(place_fcc(binary_composition(1000, 3.0, 0.0), 0.45), PlacementError);
  EXPECT_THROW(place_fcc(binary_composition(2916, 3.0, 0.5), 0.45), PlacementError);
  EXPECT_THROW(place_fcc(binary_composition(500, 3.0, 0.0), 0.75), PlacementError);
}

TEST(Rsa, ReachesPhi0WithoutOverlap) {
  for (double phi : {0.05, 0.25}) {
    Rng rng(11, 0);
    const HardSphereState s = place_random(binary_composition(2916, 3.0, 0.5), phi, rng, 100000);
    EXPECT_EQ(s.size(), 2916u);
    EXPECT_NEAR(s.packing_fraction(), phi, 1e-14);
    EXPECT_GE(min_gap(s), 0.0);
    for (const auto& p : s.position)
      for (double x : p) {
        EXPECT_GE(x, 0.0);
        EXPECT_LT(x, s.box);
      }
  }
  Rng rng(12, 0);
  const HardSphereState mono = place_random(binary_composition(1000, 3.0, 0.0), 0.3, rng, 100000);
  EXPECT_GE(min_gap(mono), 0.0);
}

TEST(Rsa, LargeGrainsFirstAndSpeciesLabels) {
  Rng rng(5, 0);
  const HardSphereState s = place_random(binary_composition(700, 3.0, 0.5), 0.05, rng, 100000);
  std::size_t large = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(s.diameter[i], s.species[i] == 1 ? 3.0 : 1.0);
    EXPECT_EQ(s.id[i], static_cast<std::int64_t>(i));
    large += s.species[i] == 1;
  }
  EXPECT_EQ(large, 25u);
}

TEST(Rsa, UnreachablePhiIsAnError) {
  Rng rng(1, 0);
  try {
    place_random(binary_composition(500, 3.0, 0.0), 0.45, rng, 20000);
    FAIL() << "RSA reached 0.45";
  } catch (const PlacementError& e) {
    EXPECT_NE(std::string(e.what()).find("jammed"), std::string::npos);
  }
}

TEST(Velocities, ZeroMomentumUnitTemperature) {
  Rng rng(2, 0);
  HardSphereState s = place_random(binary_composition(700, 3.0, 0.5), 0.1, rng, 100000);
  assign_velocities(s, rng);
  const auto m = s.masses();
  double p[3] = {0, 0, 0}, twice_ke = 0, scale = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      p[k] += m[i] * s.velocity[i][k];
      twice_ke += m[i] * s.velocity[i][k] * s.velocity[i][k];
      scale += m[i] * std::abs(s.velocity[i][k]);
    }
  for (double pk : p) EXPECT_LT(std::abs(pk), 1e-12 * scale);
  EXPECT_NEAR(twice_ke / (3.0 * s.size()), 1.0, 1e-12);
}
