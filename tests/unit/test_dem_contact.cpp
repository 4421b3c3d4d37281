// SPDX-License-Identifier: MIT
// DEM contact laws (docs/protocol.md §3, §8): analytic forces, Hertz's contact duration, and the
// restitution of an isolated binary collision integrated with velocity Verlet — ≈ 1 undamped, ≈ 0
// at critical damping.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dem/contact_law.hpp"

using namespace phistar::engine::dem;

namespace {
struct Collision {
  double restitution, duration;
};

/// Head-on collision of two grains (masses m1, m2, radii r1, r2) approaching at speed v, integrated
/// in 1D with velocity Verlet at dt = duration / steps.
Collision collide(const ContactLaw& law, double m1, double m2, double r1, double r2, double v,
                  double steps = 100.0) {
  const double m_eff = m1 * m2 / (m1 + m2), r_eff = r1 * r2 / (r1 + r2);
  const double dt = law.contact_duration(m_eff, r_eff, v) / steps;
  double x1 = 0.0, x2 = r1 + r2 + 1e-3, v1 = v * m2 / (m1 + m2), v2 = -v * m1 / (m1 + m2);
  auto force = [&](double& f) {  // force on grain 2 (positive pushes it away)
    const double h = r1 + r2 - (x2 - x1);
    f = h > 0.0 ? law.force(h, v1 - v2, m_eff, r_eff) : 0.0;
    return h > 0.0;
  };
  double f = 0.0, t_in = -1.0, t = 0.0;
  force(f);
  for (int step = 0; step < 1000000; ++step) {
    v1 -= 0.5 * dt * f / m1, v2 += 0.5 * dt * f / m2;
    x1 += dt * v1, x2 += dt * v2;
    t += dt;
    const bool touching = force(f);
    v1 -= 0.5 * dt * f / m1, v2 += 0.5 * dt * f / m2;
    if (touching && t_in < 0.0) t_in = t;
    if (!touching && t_in >= 0.0) return {(v2 - v1) / v, t - t_in};
    // Still in contact long after a collision time: report the residual separation speed (no
    // rebound).
    if (touching && t - t_in > 20.0 * law.contact_duration(m_eff, r_eff, v))
      return {(v2 - v1) / v, INFINITY};
  }
  return {NAN, NAN};
}
}  // namespace

TEST(ContactLaw, AnalyticForces) {
  ContactLaw linear{ContactModel::linear, 1e4, 0.0};
  EXPECT_DOUBLE_EQ(linear.force(1e-4, 0.0, 0.5, 0.25), 1.0);
  ContactLaw hertz{ContactModel::hertz, 2e4, 0.0};  // κ = 2e4: Ẽ = κ^{3/2} = 2.83e6
  // Two grains of diameter d = 1: f = (Ẽ/3) √d h^{3/2}.
  const double h = 1e-4;
  EXPECT_NEAR(hertz.force(h, 0.0, 0.5, 0.25), std::pow(2e4, 1.5) / 3.0 * std::pow(h, 1.5), 1e-12);
}

TEST(ContactLaw, TakesTheStiffnessLevelAndConvertsItOnce) {
  // κ as given, whatever the law: h/d ~ 1/κ at the stress scale for both.
  for (double level : {10.0, 3e3, 1e4, 3.7e4, 1e5, 1e9}) {
    const ContactLaw linear{ContactModel::linear, level}, hertz{ContactModel::hertz, level};
    EXPECT_EQ(linear.level(), level);
    EXPECT_EQ(hertz.level(), level);
    EXPECT_EQ(linear.stiffness(), level);                // k_n = κ P d
    EXPECT_EQ(hertz.stiffness(), std::pow(level, 1.5));  // Ẽ = κ^{3/2} P
    EXPECT_EQ(hertz.at_level(level / 7.0).at_level(level).stiffness(), hertz.stiffness());
    EXPECT_EQ(hertz.with_model(ContactModel::linear).stiffness(), level);
    // The typical overlap of a small–small contact carrying P d² is d/κ for both laws (to the
    // Hertz prefactor): f(h = 1/κ) ≈ P d² · O(1).
    EXPECT_DOUBLE_EQ(linear.force(1.0 / level, 0.0, 0.5, 0.25), 1.0);
    EXPECT_NEAR(hertz.force(1.0 / level, 0.0, 0.5, 0.25), 1.0 / 3.0, 1e-12);
  }
}

TEST(ContactLaw, TensileViscousForceOnlyWhenAllowed) {
  ContactLaw pull{ContactModel::linear, 1e4, 1.0, true},
      clip{ContactModel::linear, 1e4, 1.0, false};
  EXPECT_LT(pull.force(1e-6, -10.0, 0.5, 0.25), 0.0);  // fast separation: the viscous term pulls
  EXPECT_EQ(clip.force(1e-6, -10.0, 0.5, 0.25), 0.0);  // ... unless clipped
}

TEST(ContactLaw, UndampedCollisionIsElasticWithHertzDuration) {
  for (const ContactLaw& law :
       {ContactLaw{ContactModel::linear, 1e4, 0.0}, ContactLaw{ContactModel::hertz, 2e3, 0.0}}) {
    const Collision c = collide(law, 1.0, 27.0, 0.5, 1.5, 0.1);
    EXPECT_NEAR(c.restitution, 1.0, 2e-3);
    const double expected = law.contact_duration(27.0 / 28.0, 0.375, 0.1);
    EXPECT_NEAR(c.duration / expected, 1.0, 0.03);
  }
}

TEST(ContactLaw, CriticalDampingGivesZeroRestitution) {
  for (const ContactLaw& law :
       {ContactLaw{ContactModel::linear, 1e4, 1.0}, ContactLaw{ContactModel::hertz, 2e3, 1.0}}) {
    for (double mass2 : {1.0, 27.0})
      for (double steps :
           {100.0, 20.0}) {  // 20: the DEM's default step (DemOptions::time_step_fraction 0.05)
        const Collision c = collide(law, 1.0, mass2, 0.5, std::cbrt(mass2) * 0.5, 0.1, steps);
        std::printf("model %d, masses 1:%g, %g steps per contact duration: restitution %.2e\n",
                    static_cast<int>(law.model()), mass2, steps, c.restitution);
        // No rebound: the overlap decays (linear: e ~ 1e-13; Hertz, whose stiffness vanishes with
        // h: ~5e-6).
        EXPECT_LT(std::abs(c.restitution), 1e-4);
      }
  }
}

TEST(ContactLaw, ClippedCriticalDampingRestitution) {
  // Linear spring–dashpot at ζ = 1 released when the force vanishes: e = exp(−2) (analytic).
  const Collision linear =
      collide(ContactLaw{ContactModel::linear, 1e4, 1.0, false}, 1.0, 27.0, 0.5, 1.5, 0.1);
  EXPECT_NEAR(linear.restitution, std::exp(-2.0), 0.02 * std::exp(-2.0));
  const Collision hertz =
      collide(ContactLaw{ContactModel::hertz, 2e3, 1.0, false}, 1.0, 1.0, 0.5, 0.5, 0.1);
  std::printf("clipped Hertz at critical damping: restitution %.4f\n", hertz.restitution);
  EXPECT_GT(hertz.restitution, 0.05);
  EXPECT_LT(hertz.restitution, 0.2);
}
