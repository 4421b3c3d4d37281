// SPDX-License-Identifier: MIT
// Analytic contact times of the event-driven stage (collision_time.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "ls/collision_time.hpp"

using phistar::engine::collision_time;
using phistar::engine::kNever;
using phistar::engine::shell_exit_time;

namespace {
double dot(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double ct(const double r[3], const double v[3], double sigma, double a) {
  return collision_time(dot(r, v), dot(r, r), dot(v, v), sigma, a);
}
}  // namespace

TEST(CollisionTime, HeadOnApproach) {
  const double r[3] = {3, 0, 0}, v[3] = {-1, 0, 0};
  EXPECT_DOUBLE_EQ(ct(r, v, 1.0, 0.0), 2.0);  // gap 2 closed at speed 1
}

TEST(CollisionTime, GlancingAndMiss) {
  const double r[3] = {3, 0.6, 0}, v[3] = {-1, 0, 0};
  EXPECT_NEAR(ct(r, v, 1.0, 0.0), 3.0 - std::sqrt(1.0 - 0.36), 1e-14);
  const double miss[3] = {3, 1.2, 0};
  EXPECT_EQ(ct(miss, v, 1.0, 0.0), kNever);
}

TEST(CollisionTime, RecedingNeverWithoutGrowth) {
  const double r[3] = {3, 0, 0}, v[3] = {1, 0, 0};
  EXPECT_EQ(ct(r, v, 1.0, 0.0), kNever);
}

TEST(CollisionTime, GrowthCatchesRecedingPair) {
  // |r + v t| = 3 + t, σ = 1 + 3t → 3 + t = 1 + 3t → t = 1.
  const double r[3] = {3, 0, 0}, v[3] = {1, 0, 0};
  EXPECT_NEAR(ct(r, v, 1.0, 3.0), 1.0, 1e-14);
}

TEST(CollisionTime, GrowthAndApproach) {
  // 3 − t = 1 + t → t = 1.
  const double r[3] = {3, 0, 0}, v[3] = {-1, 0, 0};
  EXPECT_NEAR(ct(r, v, 1.0, 1.0), 1.0, 1e-14);
}

TEST(CollisionTime, OverlappedApproachingCollidesNow) {
  const double r[3] = {0.999, 0, 0}, v[3] = {-1, 0, 0};
  EXPECT_EQ(ct(r, v, 1.0, 0.0), 0.0);
}

TEST(CollisionTime, OpeningPairIsCaughtByFasterGrowth) {
  // Receding at 0.6 while σ grows at 1: |2 + 0.6t| = 1 + t → t = 2.5 (B > 0 but A < 0).
  const double r[3] = {2, 0, 0}, v[3] = {0.6, 0, 0};
  EXPECT_NEAR(ct(r, v, 1.0, 1.0), 2.5, 1e-14);
}

TEST(CollisionTime, OverlappedOpeningPairSeparates) {
  const double r[3] = {0.999, 0, 0}, v[3] = {1, 0, 0};
  EXPECT_EQ(ct(r, v, 1.0, 0.0), kNever);
}

TEST(CollisionTime, TangentialSlideIsCaughtByGrowth) {
  // r = (1,0,0), v = (0,1,0): |r+vt|² = 1 + t²; σ = 1 + a t with a = 0.5: (1+0.5t)² = 1 + t + 0.25t² → B = −0.5 < 0:
  // touching and closing in the growing frame, so it collides now.
  const double r[3] = {1, 0, 0}, v[3] = {0, 1, 0};
  EXPECT_EQ(ct(r, v, 1.0, 0.5), 0.0);
  // Slightly separated: C > 0, the positive root of (0.75)t² − t + (r² − 1) = 0 (A = 1 − 0.25, B = −0.5).
  const double rs[3] = {1.01, 0, 0};
  const double rr = 1.01 * 1.01, A = 0.75, B = -0.5, C = rr - 1.0;
  const double expected = (-B - std::sqrt(B * B - A * C)) / A;
  EXPECT_NEAR(ct(rs, v, 1.0, 0.5), expected, 1e-14);
}

TEST(CollisionTime, NoCancellationForTinyGap) {
  // Gap 1e-12 closed at speed 1: the naive formula loses every digit; the stable one keeps ~all.
  const double r[3] = {1.0 + 1e-12, 0, 0}, v[3] = {-1, 0, 0};
  EXPECT_NEAR(ct(r, v, 1.0, 0.0), 1e-12, 1e-16);
}

TEST(ShellExit, StraightLineAndGrowth) {
  // Sphere at the centre of a shell with room 1 (R − r), moving at speed 2: exits at 0.5.
  EXPECT_DOUBLE_EQ(shell_exit_time(0.0, 0.0, 4.0, 1.0, 0.0), 0.5);
  // Not moving but growing at 0.25: room 1 used up at t = 4.
  EXPECT_DOUBLE_EQ(shell_exit_time(0.0, 0.0, 0.0, 1.0, 0.25), 4.0);
  // Moving at 1 and growing at 1: 1·t = 1 − t → t = 0.5.
  EXPECT_DOUBLE_EQ(shell_exit_time(0.0, 0.0, 1.0, 1.0, 1.0), 0.5);
  // Already touching: rebuild now.
  EXPECT_EQ(shell_exit_time(0.0, 1.0, 1.0, 1.0, 0.0), 0.0);
}
