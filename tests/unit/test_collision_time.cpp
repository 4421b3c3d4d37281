// SPDX-License-Identifier: MIT
// Analytic contact times of the event-driven stage (collision_time.hpp), and the branch-free form's
// bits equal to the branching one's over every case.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "ls/collision_time.hpp"

using phistar::engine::collision_time;
using phistar::engine::collision_time_of;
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
  // r = (1,0,0), v = (0,1,0): |r+vt|² = 1 + t²; σ = 1 + a t with a = 0.5: (1+0.5t)² = 1 + t +
  // 0.25t² → B = −0.5 < 0: touching and closing in the growing frame, so it collides now.
  const double r[3] = {1, 0, 0}, v[3] = {0, 1, 0};
  EXPECT_EQ(ct(r, v, 1.0, 0.5), 0.0);
  // Slightly separated: C > 0, the positive root of (0.75)t² − t + (r² − 1) = 0 (A = 1 − 0.25, B =
  // −0.5).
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

TEST(CollisionTime, BranchFreeFormGivesTheSameBitsInEveryCase) {
  // Random pairs around contact (overlapped or not, closing or opening, growth faster or slower
  // than the relative speed, near misses with D < 0), exact zeros, a touching pair and a tiny gap:
  // the predictions must agree to the bit.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::int64_t cases[5] = {0, 0, 0, 0,
                           0};  // C ≤ 0, receding, near miss, B < 0 root, B ≥ 0 root (growth)
  std::int64_t differ = 0;
  auto check = [&](double rv, double rr, double vv, double sigma, double a) {
    const double B = rv - sigma * a, C = rr - sigma * sigma, A = vv - a * a;
    const double want = collision_time(rv, rr, vv, sigma, a), got = collision_time_of(B, C, A);
    differ += std::memcmp(&want, &got, sizeof want) != 0;
    const double D = B * B - A * C;
    ++cases[C <= 0.0 ? 0 : (B >= 0.0 && A >= 0.0) ? 1 : D < 0.0 ? 2 : B < 0.0 ? 3 : 4];
  };
  for (int k = 0; k < 200000; ++k) {
    const double r[3] = {1.0 + 0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng)},
                 v[3] = {u(rng), u(rng), u(rng)};
    const double sigma = 1.0 + 0.1 * u(rng), a = k % 3 == 0 ? 0.0 : std::abs(u(rng));
    check(dot(r, v), dot(r, r), dot(v, v), sigma, a);
  }
  check(0.0, 1.0, 0.0, 1.0, 0.0);           // touching, at rest
  check(-1.0, 1.0 + 2e-12, 1.0, 1.0, 0.0);  // tiny gap, closing
  check(0.0, 4.0, 0.0, 1.0, 0.0);           // apart, at rest: never
  check(0.0, 4.0, 0.0, 1.0, 0.5);           // apart, at rest, growing
  EXPECT_EQ(differ, 0);
  for (const auto n : cases) EXPECT_GT(n, 100) << "a case the random pairs did not reach";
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
