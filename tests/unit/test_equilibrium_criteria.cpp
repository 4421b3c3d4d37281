// SPDX-License-Identifier: MIT
// The equilibrium verdict and the Φ drift window as plain data: every criterion must hold strictly,
// and the drift is measured against the latest check at least a window back, infinite until a
// window has run.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/equilibrium_criteria.hpp"

using namespace phistar::engine::dem;

TEST(EquilibriumCriteria, EveryCriterionMustHoldStrictly) {
  const EquilibriumTolerances tol;  // 1e-4 force, 1e-4 stress, 1e-8 kinetic, 1e-5 drift
  EquilibriumCheck c;
  c.max_force = 0.5e-4, c.stress_error = 0.5e-4, c.kinetic_per_grain = 0.5e-8, c.phi_drift = 0.5e-5;
  EXPECT_TRUE(meets(tol, c));
  for (double EquilibriumCheck::*field :
       {&EquilibriumCheck::max_force, &EquilibriumCheck::stress_error,
        &EquilibriumCheck::kinetic_per_grain, &EquilibriumCheck::phi_drift}) {
    EquilibriumCheck off = c;
    off.*field = 2.0 * (c.*field);  // twice the value: at or past its tolerance
    EXPECT_FALSE(meets(tol, off));
  }
  EquilibriumCheck at = c;
  at.max_force = tol.force;  // strictly below, not at
  EXPECT_FALSE(meets(tol, at));
  at = c;
  at.phi_drift = INFINITY;  // no full window yet
  EXPECT_FALSE(meets(tol, at));
}

TEST(EquilibriumCriteria, TheDriftIsMeasuredOverTheWindowAndInfiniteBeforeOne) {
  PhiDriftWindow w(10.0);
  EXPECT_EQ(w.record(0.0, 0.60), INFINITY);
  EXPECT_EQ(w.record(5.0, 0.61), INFINITY);
  EXPECT_EQ(w.record(9.5, 0.62), INFINITY);
  EXPECT_NEAR(w.record(10.0, 0.625), 0.025, 1e-15);    // against t = 0
  EXPECT_NEAR(w.record(15.5, 0.63), 0.02, 1e-15);      // t = 5: the latest ≥ a window back
  EXPECT_NEAR(w.record(20.0, 0.6305), 0.0055, 1e-15);  // t = 10, exactly a window back
  EXPECT_EQ(w.history().front().first, 10.0);
  PhiDriftWindow restored(10.0);
  restored.restore(w.history());
  EXPECT_EQ(restored.record(30.0, 0.631), w.record(30.0, 0.631));
  w.clear();
  EXPECT_EQ(w.record(31.0, 0.7), INFINITY);  // a new stiffness stage starts the window again
}
