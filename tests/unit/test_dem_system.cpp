// SPDX-License-Identifier: MIT
// Serial DEM compaction: an FCC crystal compressed by the pressure controller must land on the
// analytic equilibrium — every contact carrying f = P (d − h)² / (2√2) and Φ = π/(3√2) · (d / (d −
// h))³ with h the overlap of that force (linear: h = f/k_n; Hertz: f = (Ẽ/3) √d h^{3/2}); the
// stress scale is the unit (P = 7 runs bit for bit as P = 1); an axis driven at a strain rate
// follows it exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "dem/dem_system.hpp"
#include "ls/placement.hpp"
#include "ls/seeding.hpp"

using namespace phistar::engine;
using namespace phistar::engine::dem;

namespace {
/// Overlap h solving f(h) = (1 − h)² / (2√2) at P = 1, d = 1, by fixed-point iteration.
double fcc_overlap(const ContactLaw& law) {
  double h = 0.0;
  for (int k = 0; k < 100; ++k) {
    const double f = (1.0 - h) * (1.0 - h) / (2.0 * std::numbers::sqrt2);
    h = law.model() == ContactModel::linear ? f / law.stiffness()
                                            : std::pow(3.0 * f / law.stiffness(), 2.0 / 3.0);
  }
  return h;
}
}  // namespace

TEST(DemSystem, FccLandsOnTheAnalyticEquilibrium) {
  for (const ContactLaw& law :
       {ContactLaw{ContactModel::linear, 1e4, 1.0}, ContactLaw{ContactModel::hertz, 1e4, 1.0}}) {
    HardSphereState fcc = place_fcc(binary_composition(108, 3.0, 0.0), 0.70);
    DemOptions options;
    options.law = law;
    DemSystem dem(fcc, options);
    const EquilibriumCheck c = dem.run_to_equilibrium(200000);
    ASSERT_TRUE(c.equilibrated) << "stress error " << c.stress_error << ", max force "
                                << c.max_force;
    EXPECT_EQ(c.rattlers, 0u);
    EXPECT_EQ(c.contacts, 6u * 108u);  // z = 12
    const double h = fcc_overlap(law);
    const double phi =
        std::numbers::pi / (3.0 * std::numbers::sqrt2) * std::pow(1.0 / (1.0 - h), 3);
    EXPECT_NEAR(dem.packing_fraction(), phi, 1e-4 * h) << "model " << static_cast<int>(law.model());
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(dem.stress()(a, a), 1.0, options.tolerances.stress);
  }
}

TEST(DemSystem, AStiffnessContinuationEndsOnTheAnalyticEquilibriumOfTheFinalStiffness) {
  // Stages κ/100 → κ/10 → κ: each begins once the previous one met every criterion, κ ramps over
  // continuation_ramp, and the run ends on the FCC oracle of the law's own stiffness, at its time
  // step.
  for (const ContactLaw& law :
       {ContactLaw{ContactModel::linear, 1e5, 1.0}, ContactLaw{ContactModel::hertz, 1e4, 1.0}}) {
    HardSphereState fcc = place_fcc(binary_composition(108, 3.0, 0.0), 0.70);
    DemOptions options;
    options.law = law;
    const double level = law.level();
    options.continuation_start = level / 100.0;
    DemSystem dem(fcc, options);
    const double dt_first = dem.time_step();
    const EquilibriumCheck c = dem.run_to_equilibrium(400000);
    ASSERT_TRUE(c.equilibrated) << "stress error " << c.stress_error << ", max force "
                                << c.max_force;
    const auto& stages = dem.stiffness_stages();
    ASSERT_EQ(stages.size(), 3u);
    EXPECT_EQ(stages[0].level, level / 100.0);
    EXPECT_NEAR(stages[1].level, level / 10.0, 1e-9 * level);
    EXPECT_EQ(stages[2].level, level);
    EXPECT_GT(stages[1].time, options.phi_drift_window);  // a full drift window at the first stage
    EXPECT_GT(stages[2].time,
              stages[1].time + options.continuation_ramp + options.phi_drift_window);
    EXPECT_EQ(dem.contact_law().stiffness(), law.stiffness());
    EXPECT_EQ(dem.time_step(), time_step(options.law, options.time_step_fraction));
    EXPECT_NEAR(dt_first / dem.time_step(), 10.0, 1e-9);  // dt ∝ κ^{-1/2} for both laws (time_step)
    EXPECT_EQ(c.contacts, 6u * 108u);
    const double h = fcc_overlap(law);
    const double phi =
        std::numbers::pi / (3.0 * std::numbers::sqrt2) * std::pow(1.0 / (1.0 - h), 3);
    EXPECT_NEAR(dem.packing_fraction(), phi, 1e-4 * h) << "model " << static_cast<int>(law.model());
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(dem.stress()(a, a), 1.0, options.tolerances.stress);
  }
}

TEST(DemSystem, ANonFiniteStateStopsTheRun) {
  // A NaN must not be summed silently into the controller's stress: the exact sums refuse it,
  // whether it is in the seed or appears during the run (here: put into a saved state, which is
  // restored without recomputing forces).
  HardSphereState fcc = place_fcc(binary_composition(108, 3.0, 0.0), 0.70);
  DemOptions options;
  options.initial_velocity_scale = 1.0;
  HardSphereState bad = fcc;
  bad.velocity[17] = {std::nan(""), 0.0, 0.0};
  EXPECT_THROW(DemSystem(bad, options), std::overflow_error);
  DemSnapshot saved = DemSystem(fcc, options).snapshot();
  for (auto& g : saved.grains)
    if (g.gid == 17) g.u[0] = std::nan("");
  DemSystem dem(saved, options);
  EXPECT_THROW(
      {
        for (int k = 0; k < 10; ++k) dem.step();
      },
      std::overflow_error);
  // The diagnostic names the offending grain and only it.
  const std::string report = non_finite_report(dem.particles());
  EXPECT_NE(report.find("gid 17 "), std::string::npos) << report;
  EXPECT_EQ(std::count(report.begin(), report.end(), '\n'), 1) << report;
  EXPECT_EQ(non_finite_report(DemSystem(fcc, options).particles()), "");
}

TEST(DemSystem, AnExplodingOverlapStopsTheRunNamingThePair) {
  HardSphereState fcc = place_fcc(binary_composition(108, 3.0, 0.0), 0.70);
  DemOptions options;
  DemSnapshot saved = DemSystem(fcc, options).snapshot();
  Vec3 centre{};
  for (const auto& g : saved.grains)
    if (g.gid == 0) centre = g.s;
  for (auto& g : saved.grains)
    if (g.gid == 1) g.s = {centre[0] + 0.01, centre[1], centre[2]};  // a centre inside grain 0
  DemSystem dem(saved, options);
  try {
    dem.check();
    ADD_FAILURE() << "no blow-up reported";
  } catch (const BlowUpError& e) {
    EXPECT_NE(std::string(e.what()).find("smaller radius"), std::string::npos) << e.what();
    EXPECT_NE(e.pairs().find("gids 0 and 1:"), std::string::npos) << e.pairs();
  }
  EXPECT_LT(DemSystem(fcc, options).check().max_overlap, 1e-12);  // grains just touching
}

TEST(DemSystem, TheControllerDoesNotChatterWhenTheDashpotsOutweighTheSprings) {
  // With τ_c below the contacts' c/k (here 0.005 τ against 2√(m_eff/k) = 0.014 τ), an explicit
  // controller has loop gain −Γ/(C τ_c) ≈ −3 and the strain rate flips between its caps every step;
  // treating the dashpots' response implicitly keeps the FCC oracle reachable.
  HardSphereState fcc = place_fcc(binary_composition(108, 3.0, 0.0), 0.70);
  DemOptions options;
  options.relaxation_time = 0.005;
  DemSystem dem(fcc, options);
  const EquilibriumCheck c = dem.run_to_equilibrium(200000);
  ASSERT_TRUE(c.equilibrated) << "stress error " << c.stress_error << ", max force " << c.max_force;
  const double h = fcc_overlap(options.law);
  EXPECT_NEAR(dem.packing_fraction(),
              std::numbers::pi / (3.0 * std::numbers::sqrt2) * std::pow(1.0 / (1.0 - h), 3),
              1e-4 * h);
}

namespace {
/// Conventional cubic-cell edges (a_x, a_y = a_z) of an FCC crystal of linear contacts (k_n = k, d
/// = 1) under the stresses (σ_x, σ_y, σ_y): the crystal deforms affinely (each grain's forces
/// cancel by symmetry); the contacts along (±1, ±1, 0) and (±1, 0, ±1) have length ½√(a_x² + a_y²),
/// those along (0, ±1, ±1) a_y/√2, and with 4 grains per cubic cell σ_aa = (4 / a_x a_y²) Σ over a
/// grain's 6 pairs f |l| n_a². Newton's method from the cube.
std::pair<double, double> fcc_edges_under(double k, double sx, double sy) {
  const auto stress = [k](double ax, double ay) {
    const double l1 = 0.5 * std::hypot(ax, ay), l2 = ay / std::numbers::sqrt2, f1 = k * (1.0 - l1),
                 f2 = k * (1.0 - l2);
    const double density = 4.0 / (ax * ay * ay);
    return std::pair{
        density * 4.0 * f1 * l1 * (0.5 * ax / l1) * (0.5 * ax / l1),
        density * (2.0 * f1 * l1 * (0.5 * ay / l1) * (0.5 * ay / l1) + 2.0 * f2 * l2 * 0.5)};
  };
  double ax = std::numbers::sqrt2, ay = std::numbers::sqrt2;
  for (int it = 0; it < 50; ++it) {
    const auto [x, y] = stress(ax, ay);
    const double e = 1e-9;
    const auto [xa, ya] = stress(ax + e, ay);
    const auto [xb, yb] = stress(ax, ay + e);
    const double j11 = (xa - x) / e, j12 = (xb - x) / e, j21 = (ya - y) / e, j22 = (yb - y) / e;
    const double det = j11 * j22 - j12 * j21, rx = sx - x, ry = sy - y;
    ax += (j22 * rx - j12 * ry) / det, ay += (j11 * ry - j21 * rx) / det;
  }
  return {ax, ay};
}
}  // namespace

TEST(DemSystem, FccUnderAnAxialStressLandsOnTheAffineCrystalWhateverTheShapeControllerTime) {
  // Per-axis targets (σ1, σ3, σ3): the cell must take the analytic shape, the deviatoric part of
  // the error being relaxed on its own τ (deviatoric_relaxation_time), here equal to, 10× shorter
  // than and 3× longer than τ_c.
  const auto [ax, ay] = fcc_edges_under(1e4, 1.1, 1.0);
  ASSERT_GT(ay / ax, 1.0 + 1e-6);  // compressed most along x
  for (const double shape : {0.05, 0.005, 0.15}) {
    HardSphereState fcc = place_fcc(binary_composition(108, 3.0, 0.0), 0.70);
    DemOptions options;
    options.target_stress = {1.1, 1.0, 1.0};
    options.deviatoric_relaxation_time = shape;
    DemSystem dem(fcc, options);
    const EquilibriumCheck c = dem.run_to_equilibrium(400000);
    ASSERT_TRUE(c.equilibrated) << "shape τ " << shape << ": stress error " << c.stress_error;
    EXPECT_EQ(c.contacts, 6u * 108u);
    const Vec3& L = dem.cell().length;
    EXPECT_NEAR(L[1] / L[0], ay / ax, 1e-7) << "shape τ " << shape;
    EXPECT_NEAR(L[2] / L[0], ay / ax, 1e-7) << "shape τ " << shape;
    EXPECT_NEAR(dem.packing_fraction(), 2.0 * std::numbers::pi / (3.0 * ax * ay * ay), 1e-8)
        << "shape τ " << shape;
    EXPECT_NEAR(dem.stress()(0, 0), 1.1, 1.1 * options.tolerances.stress);
    EXPECT_NEAR(dem.stress()(1, 1), 1.0, options.tolerances.stress);
  }
}

TEST(DemSystem, TheSettlingDragWaitsForPhiToSettleThenDampsTheFluctuatingVelocitiesAtItsRate) {
  // A dilute gas in a fixed cell (no contact within the test): Φ is constant, so the drag must
  // switch on at the first check with a full drift window, and not before; before it the kinetic
  // energy is conserved, after it it decays as exp(−2γ t).
  HardSphereState gas = place_fcc(binary_composition(108, 3.0, 0.0), 0.01);
  for (std::size_t i = 0; i < gas.size(); ++i)  // grains move < 0.4 d in 20 τ, gaps are ≈ 3 d
    gas.velocity[i] = {0.02 * std::sin(1.0 * i), 0.02 * std::cos(2.0 * i),
                       0.02 * std::sin(3.0 * i + 1.0)};
  DemOptions options;
  options.initial_velocity_scale = 1.0;
  options.settle_damping = 0.25;
  DemSystem dem(gas, options);
  dem.fix_cell(true);
  auto kinetic = [&] {
    const auto& p = dem.particles();
    double e = 0.0;
    for (std::size_t i = 0; i < p.owned; ++i)
      e +=
          0.5 * p.mass[i] * (p.u[i][0] * p.u[i][0] + p.u[i][1] * p.u[i][1] + p.u[i][2] * p.u[i][2]);
    return e;
  };
  const double e0 = kinetic();
  ASSERT_GT(e0, 0.0);
  dem.run_until(9.0);
  EXPECT_LT(dem.settled_since(), 0.0) << "switched on before a drift window had passed";
  EXPECT_NEAR(kinetic(), e0, 1e-12 * e0);
  dem.run_until(11.0);
  ASSERT_GE(dem.settled_since(), options.phi_drift_window);
  EXPECT_LT(dem.settled_since(), options.phi_drift_window + 0.5 + dem.time_step())
      << "checks come every 0.5 τ";
  const double t1 = dem.time(), e1 = kinetic();
  dem.run_until(20.0);
  EXPECT_NEAR(kinetic() / e1, std::exp(-2.0 * options.settle_damping * (dem.time() - t1)), 1e-4);
  EXPECT_EQ(dem.check().max_overlap, 0.0) << "grains touch: the gas is not dilute";
}

TEST(DemSystem, TheActiveSkinChangesNoBitOfTheTrajectory) {
  // A compaction from a seeded binary state, with the force kernel over the whole list (active_skin
  // = skin) and over pairs within a thin gap, re-sorted often: every grain's position and velocity
  // must be the same bits.
  SeedSpec spec;
  spec.composition = binary_composition(300, 3.0, 0.5);
  spec.phi0 = 0.05, spec.phi1 = 0.66, spec.growth_rate = 0.05;
  const HardSphereState seed = run_seeding(spec).state;
  DemOptions whole, thin;
  whole.active_skin = whole.skin;
  thin.active_skin = 0.01;
  DemSystem a(seed, whole), b(seed, thin);
  for (int k = 0; k < 8000; ++k) a.step(), b.step();
  ASSERT_GT(b.neighbours().activations(), b.neighbours().builds() + 10)
      << "the re-sort was not exercised";
  ASSERT_LT(b.neighbours().active().entry.size(), a.neighbours().active().entry.size());
  EXPECT_GT(a.contacts().size(), seed.size());  // touching pairs: a contact network, not a gas
  EXPECT_TRUE(a.particles().s == b.particles().s);
  EXPECT_TRUE(a.particles().u == b.particles().u);
  EXPECT_EQ(a.cell().length, b.cell().length);
  for (const double bad :
       {0.0, -0.1, whole.skin + 0.1}) {  // outside (0, skin]: refused, not clamped
    DemOptions o;
    o.active_skin = bad;
    EXPECT_THROW(DemSystem(seed, o), std::invalid_argument) << bad;
  }
}

TEST(DemSystem, HowARunIsSplitChangesNoBitOfTheTrajectory) {
  // The checks (Φ history, the settling drag's start, the end of the run) sit on a grid of absolute
  // times, so a run in one call and the same run in calls of odd lengths (progress intervals,
  // restarts) are the same bits.
  SeedSpec spec;
  spec.composition = binary_composition(300, 3.0, 0.5);
  spec.phi0 = 0.05, spec.phi1 = 0.66, spec.growth_rate = 0.05;
  const HardSphereState seed = run_seeding(spec).state;
  DemOptions options;
  options.phi_drift_window = 2.0,
  options.settle_drift = 1e-3;  // the drag switches on within the run
  DemSystem whole(seed, options), split(seed, options);
  whole.check(), split.check();  // step 0, as `phistar run` does
  const EquilibriumCheck a = whole.run_until(30.0);
  EquilibriumCheck b;
  for (double t = 0.7; split.time() < 30.0; t += 1.3) b = split.run_until(std::min(t, 30.0));
  ASSERT_GE(whole.settled_since(), 0.0) << "the drag never switched on";
  EXPECT_EQ(whole.settled_since(), split.settled_since());
  EXPECT_EQ(whole.steps(), split.steps());
  EXPECT_EQ(a.equilibrated, b.equilibrated);
  EXPECT_EQ(a.max_force, b.max_force);
  EXPECT_TRUE(whole.particles().s == split.particles().s);
  EXPECT_TRUE(whole.particles().u == split.particles().u);
  EXPECT_EQ(whole.cell().length, split.cell().length);
}

namespace {
HardSphereState seeded_binary() {
  SeedSpec spec;
  spec.composition = binary_composition(300, 3.0, 0.5);
  spec.phi0 = 0.05, spec.phi1 = 0.66, spec.growth_rate = 0.05;
  return run_seeding(spec).state;
}
}  // namespace

TEST(DemSystem, TheStressScaleIsTheUnitSoP7RunsBitForBitAsP1) {
  // κ, τ and every tolerance are in units of the stress scale P (the smallest prescribed stress):
  // stresses (7, 7, 7) and (14, 7, 7) are the states (1, 1, 1) and (2, 1, 1) — the same
  // dimensionless trajectory, bit for bit, through contacts, the controller and the checks.
  const HardSphereState seed = seeded_binary();
  for (const auto& [unit, scaled] :
       {std::pair{Vec3{1, 1, 1}, Vec3{7, 7, 7}}, std::pair{Vec3{2, 1, 1}, Vec3{14, 7, 7}}}) {
    DemOptions a, b;
    a.target_stress = unit, b.target_stress = scaled;
    DemSystem one(seed, a), seven(seed, b);
    EXPECT_EQ(one.stress_scale(), 1.0);
    EXPECT_EQ(seven.stress_scale(), 7.0);
    EXPECT_EQ(seven.targets()[0].value, unit[0]);
    EXPECT_EQ(seven.targets()[1].value, 1.0);
    EquilibriumCheck c1, c7;
    for (int k = 0; k < 6000; ++k) {
      one.step(), seven.step();
      if (k % 1000 == 999) c1 = one.check(), c7 = seven.check();
    }
    EXPECT_GT(one.contacts().size(), seed.size()) << "a contact network, not a gas";
    EXPECT_TRUE(one.particles().s == seven.particles().s);
    EXPECT_TRUE(one.particles().u == seven.particles().u);
    EXPECT_EQ(one.cell().length, seven.cell().length);
    EXPECT_EQ(one.cell().strain_rate, seven.cell().strain_rate);
    EXPECT_TRUE(one.stress() == seven.stress());
    EXPECT_EQ(c1.stress_error, c7.stress_error);
    EXPECT_EQ(c1.max_force, c7.max_force);
    EXPECT_EQ(c1.kinetic_per_grain, c7.kinetic_per_grain);
    EXPECT_EQ(c1.rattlers, c7.rattlers);
  }
}

TEST(DemSystem, AnAxisDrivenAtAStrainRateFollowsItWhileTheOthersHoldTheirStress) {
  // FCC with x and y at σ = P and z shortened at ε̇ = −2e−5 / τ: L_z(t) = L_z(0) ∏ (1 + ε̇ dt)
  // exactly as the integrator applies it, the stress criterion looks at x and y only, and z
  // carries more than P.
  HardSphereState fcc = place_fcc(binary_composition(108, 3.0, 0.0), 0.70);
  DemOptions options;
  DemSystem dem(fcc, options);
  dem.run_to_equilibrium(200000);  // the isotropic crystal first
  AxisTargets targets = dem.targets();
  const double rate = -2e-5;
  targets[2] = {AxisMode::strain_rate, rate};
  dem.set_targets(targets);
  double lz = dem.cell().length[2];
  const double dt = dem.time_step();
  for (int k = 0; k < 20000; ++k) {
    dem.step();
    lz *= 1.0 + rate * dt;
  }
  EXPECT_EQ(dem.cell().strain_rate[2], rate);
  EXPECT_NEAR(dem.cell().length[2] / lz, 1.0, 1e-14);
  // Then z held (rate 0): x and y relax to P while z keeps what the shortening loaded on it, and
  // the criteria judge x and y only.
  targets[2].value = 0.0;
  dem.set_targets(targets);
  const double held = dem.cell().length[2];
  const EquilibriumCheck c = dem.run_to_equilibrium(400000);
  EXPECT_TRUE(c.equilibrated) << "stress error " << c.stress_error;
  EXPECT_EQ(dem.cell().length[2], held);
  EXPECT_GT(dem.stress()(2, 2), 1.5) << "z was not compressed";
  EXPECT_LT(std::abs(dem.stress()(0, 0) - 1.0), options.tolerances.stress);
  EXPECT_EQ(c.stress_error,
            std::max(std::abs(dem.stress()(0, 0) - 1.0), std::abs(dem.stress()(1, 1) - 1.0)));
}
