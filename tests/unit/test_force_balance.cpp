// SPDX-License-Identifier: MIT
// The static-equilibrium force criterion (force_balance.hpp): the net elastic contact force per
// non-rattler. Oracles: an FCC crystal at its analytic equilibrium is balanced; one grain moved by
// δ feels −k δ Σ n nᵀ = −4 k δ (its 12 contacts, linear law); at rest the elastic imbalance is the
// dynamics' net force; velocities, which the dashpots see, do not enter it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "dem/contact_forces.hpp"
#include "dem/contact_network.hpp"
#include "dem/dem_system.hpp"
#include "dem/force_balance.hpp"
#include "ls/placement.hpp"

using namespace phistar::engine;
using namespace phistar::engine::dem;

namespace {
const ContactLaw law{ContactModel::linear, 1e4, 1.0};

/// An FCC crystal of 108 grains, to be run to its equilibrium under P = 1.
DemOptions fcc_options() {
  DemOptions options;
  options.law = law;
  return options;
}
HardSphereState fcc() { return place_fcc(binary_composition(108, 3.0, 0.0), 0.70); }

double max_net_force(const DemParticles& p, const ContactNetwork& net) {
  double worst = 0.0;
  for (std::size_t i = 0; i < p.owned; ++i)
    if (!net.rattler[i])
      worst =
          std::max(worst, std::sqrt(p.force[i][0] * p.force[i][0] + p.force[i][1] * p.force[i][1] +
                                    p.force[i][2] * p.force[i][2]));
  return worst;
}
}  // namespace

TEST(ForceBalance, AnFccCrystalAtEquilibriumIsBalancedAndAMovedGrainFeelsFourKDelta) {
  DemSystem dem(fcc(), fcc_options());
  ASSERT_TRUE(dem.run_to_equilibrium(200000).equilibrated);
  DemParticles p = dem.particles();
  ContactNetwork net = find_contact_network(p, dem.cell(), dem.neighbours(), dem.domain());
  ASSERT_EQ(std::count(net.rattler.begin(), net.rattler.begin() + p.owned, 1), 0);
  // Each contact carries ≈ 0.35 P d²: twelve of them cancel to the rounding of the positions
  // (k ε L ≈ 1e4 · 2e-16 · 4.3 ≈ 1e-11 per contact).
  EXPECT_LT(max_elastic_imbalance(p, dem.cell(), net, law), 1e-9);

  const double delta = 1e-7;  // in d; the overlaps are ~3.5e-5 d, so every contact stays closed
  p.s[0][0] += delta / dem.cell().length[0];
  net = find_contact_network(p, dem.cell(), dem.neighbours(), dem.domain());
  const double expected = 4.0 * law.stiffness() * delta;
  EXPECT_NEAR(max_elastic_imbalance(p, dem.cell(), net, law), expected, 1e-3 * expected);
}

TEST(ForceBalance, AtRestItIsTheNetForceAndTheVelocitiesDoNotEnterIt) {
  DemSystem dem(fcc(), fcc_options());
  ASSERT_TRUE(dem.run_to_equilibrium(200000).equilibrated);
  DemParticles p = dem.particles();
  PeriodicCell cell = dem.cell();
  for (std::size_t i = 0; i < p.owned; ++i)  // a disordered crystal, at rest
    for (int a = 0; a < 3; ++a) p.s[i][a] += 2e-7 * std::sin(1.0 + 3.0 * i + a) / cell.length[a];
  for (auto& u : p.u) u = {0.0, 0.0, 0.0};
  cell.strain_rate = {0.0, 0.0, 0.0};
  const ContactNetwork net = find_contact_network(p, cell, dem.neighbours(), dem.domain());
  const double elastic = max_elastic_imbalance(p, cell, net, law);
  compute_contact_forces(p, cell, dem.neighbours(), law);
  ASSERT_GT(elastic, 1e-4);
  EXPECT_NEAR(elastic, max_net_force(p, net), 1e-9 * elastic);

  // Moving grains: the dashpots change the net force, not the elastic imbalance.
  for (std::size_t i = 0; i < p.owned; ++i)
    for (int a = 0; a < 3; ++a) p.u[i][a] = 1e-3 * std::cos(2.0 + 5.0 * i + a);
  compute_contact_forces(p, cell, dem.neighbours(), law);
  EXPECT_GT(std::abs(max_net_force(p, net) - elastic), 1e-2 * elastic);
  EXPECT_EQ(max_elastic_imbalance(p, cell, net, law), elastic);
}
