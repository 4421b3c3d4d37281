// SPDX-License-Identifier: MIT
// The stress controller on analytic models of the network (no particles): an affine elastic
// medium σ_a = σ0_a + C ε_a whose error must decay as exp(−t/τ) for the volume and exp(−t/τ_s) for
// the shape, the dashpots' response taken implicitly (no chatter however large Γ/(C τ)), the cap,
// a contact-free cell, and axes driven at a prescribed strain rate.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/stress_controller.hpp"

using namespace phistar::engine::dem;
using phistar::engine::Vec3;

namespace {

/// An affine medium: σ_aa = σ0_a + C (ε_a) − Γ ε̇_a (the dashpots resist the rate they were
/// computed at), stepped with the controller's rates at time step dt.
struct AffineMedium {
  Vec3 sigma0{1.2, 0.9, 1.05};
  double c = 50.0, gamma = 0.0;
  Vec3 strain{0, 0, 0}, rate{0, 0, 0};
  Eigen::Matrix3d stress() const {
    Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
    for (int a = 0; a < 3; ++a) s(a, a) = sigma0[a] - c * strain[a] - gamma * rate[a];
    return s;
  }
  void step(const StressController& control, double dt, double shape_tau) {
    rate = control.strain_rates(stress(), Eigen::Vector3d::Constant(c),
                                Eigen::Vector3d::Constant(gamma), rate, shape_tau);
    for (int a = 0; a < 3; ++a) strain[a] += rate[a] * dt;
  }
  double mean_error() const {
    const auto s = stress();
    return (s(0, 0) + s(1, 1) + s(2, 2)) / 3.0 - 1.0;
  }
  double shape_error(int a) const { return stress()(a, a) - 1.0 - mean_error(); }
};

}  // namespace

TEST(StressController, TheVolumeErrorRelaxesOnTauAndTheShapeOnItsOwnTau) {
  const double tau = 0.05, shape_tau = 0.2, dt = 1e-4;
  StressController control(tau, 1.0);
  control.set_targets(stress_targets({1, 1, 1}));
  AffineMedium m;  // expanding (ε < 0 is extension here: σ falls as ε grows)
  m.strain = {0, 0, 0};
  const double mean0 = m.mean_error(), shape0 = m.shape_error(0);
  const int steps = 2000;  // t = 0.2 = 4 τ = τ_s
  for (int k = 0; k < steps; ++k) m.step(control, dt, shape_tau);
  const double t = steps * dt;
  // Discrete exponential: each step multiplies the error by (1 − dt/τ) exactly here.
  EXPECT_NEAR(m.mean_error() / mean0, std::pow(1.0 - dt / tau, steps), 1e-9);
  EXPECT_NEAR(m.shape_error(0) / shape0, std::pow(1.0 - dt / shape_tau, steps), 1e-9);
  EXPECT_NEAR(m.mean_error() / mean0, std::exp(-t / tau), 2e-3);
  // One τ for both: the single-τ expression, and every axis relaxes at 1/τ.
  AffineMedium single;
  const double e0 = single.stress()(1, 1) - 1.0;
  for (int k = 0; k < steps; ++k) single.step(control, dt, tau);
  EXPECT_NEAR((single.stress()(1, 1) - 1.0) / e0, std::pow(1.0 - dt / tau, steps), 1e-9);
}

TEST(StressController, TheDashpotsResponseIsTakenImplicitlySoTheLoopDoesNotChatter) {
  // Γ/(C τ) = 20: an explicit controller (gain −Γ/(C τ)) would flip the rate's sign every step.
  // With the response taken out and put back at the new rate, the rate solves
  // σ_el − Γ ε̇ − P = C τ ε̇, i.e. it is (σ_el − P) / (C τ + Γ), and the error decays monotonically.
  const double tau = 0.05, dt = 1e-4;
  StressController control(tau, 1.0);
  control.set_targets(stress_targets({1, 1, 1}));
  AffineMedium m;
  m.gamma = 20.0 * m.c * tau;
  double previous = m.stress()(0, 0) - 1.0;
  int sign_flips = 0;
  double last_rate = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const double elastic = m.sigma0[0] - m.c * m.strain[0];
    m.step(control, dt, tau);
    EXPECT_NEAR(m.rate[0], (elastic - 1.0) / (m.c * tau + m.gamma), 1e-12);
    sign_flips += k > 0 && (m.rate[0] > 0) != (last_rate > 0);
    last_rate = m.rate[0];
    const double error = m.sigma0[0] - m.c * m.strain[0] - 1.0;
    EXPECT_LE(std::abs(error), std::abs(previous) + 1e-15);
    previous = error;
  }
  EXPECT_EQ(sign_flips, 0);
}

TEST(StressController, RatesAreCappedAndAContactFreeCellMovesAtTheCapTowardItsTarget) {
  StressController control(0.05, 0.005);
  control.set_targets(stress_targets({1, 1, 1}));
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  s(0, 0) = 100.0, s(1, 1) = 1.0 - 1e-9, s(2, 2) = 0.0;  // far above, just below, empty
  const Vec3 stiff = control.strain_rates(s, {1.0, 1.0, 1.0}, {0, 0, 0}, {0, 0, 0}, 0.05);
  EXPECT_EQ(stiff[0], 0.005);  // expand, capped
  EXPECT_NEAR(stiff[1], -1e-9 / 0.05, 1e-15);
  EXPECT_EQ(stiff[2], -0.005);
  const Vec3 loose = control.strain_rates(s, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, 0.05);
  EXPECT_EQ(loose[0], 0.005);  // no stiffness: at the cap, the sign of the error
  EXPECT_EQ(loose[1], -0.005);
  EXPECT_EQ(loose[2], -0.005);
}

TEST(StressController, AxesAtAPrescribedRateMoveAtItAndLeaveTheMeanAndTheErrorToTheOthers) {
  StressController control(0.05, 1.0);
  AxisTargets t = stress_targets({1.0, 1.0, 1.0});
  t[2] = {AxisMode::strain_rate, -3e-4};
  control.set_targets(t);
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  s(0, 0) = 1.1, s(1, 1) = 0.9, s(2, 2) = 5.0;  // z far off: it must not count
  const Vec3 r = control.strain_rates(s, {10, 10, 10}, {0, 0, 0}, {0, 0, 0}, 0.2);
  EXPECT_EQ(r[2], -3e-4);
  // mean over x and y only: 0; each axis then relaxes its shape error on τ_s
  EXPECT_NEAR(r[0], 0.1 / (10 * 0.2), 1e-15);
  EXPECT_NEAR(r[1], -0.1 / (10 * 0.2), 1e-15);
  EXPECT_NEAR(control.stress_error(s), 0.1, 1e-15);
  AxisTargets all_rates = t;
  all_rates[0] = all_rates[1] = {AxisMode::strain_rate, 0.0};
  control.set_targets(all_rates);
  EXPECT_EQ(control.stress_error(s), 0.0);
}

TEST(StressController, TheStressErrorIsRelativeToEachTarget) {
  StressController control(0.05, 1.0);
  control.set_targets(stress_targets({2.0, 1.0, 1.0}));
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  s(0, 0) = 2.002, s(1, 1) = 0.9995, s(2, 2) = 1.0;
  EXPECT_NEAR(control.stress_error(s), 1e-3, 1e-15);
}
