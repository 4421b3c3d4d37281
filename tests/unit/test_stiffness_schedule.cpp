// SPDX-License-Identifier: MIT
// The stiffness continuation as plain data: stages ×factor up to the final level (never past it),
// the geometric ramp between two stages as a function of the clock alone, the shape controller's
// τ rule, the job files' default policy, and the checks on a continuation's settings.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "dem/stiffness_schedule.hpp"

using namespace phistar::engine::dem;

TEST(StiffnessSchedule, StagesMultiplyByTheFactorUpToTheFinalLevel) {
  StiffnessSchedule s(1e5, 3e3, 10.0, 5.0);
  EXPECT_EQ(s.stages().size(), 1u);
  EXPECT_EQ(s.level_at(0.0), 3e3);
  EXPECT_TRUE(s.advance(40.0, 4000));
  EXPECT_EQ(s.stages().back().level, 3e4);
  EXPECT_EQ(s.stages().back().time, 40.0);
  EXPECT_EQ(s.stages().back().steps, 4000u);
  EXPECT_TRUE(s.advance(90.0, 9000));
  EXPECT_EQ(s.stages().back().level, 1e5);  // 3e5 capped at the final level
  EXPECT_FALSE(s.advance(150.0, 15000)) << "the last stage's equilibrium ends the run";
  EXPECT_EQ(s.stages().size(), 3u);
  StiffnessSchedule none(1e4, 0.0, 10.0, 5.0);
  EXPECT_EQ(none.stages().front().level, 1e4);
  EXPECT_FALSE(none.advance(10.0, 100));
}

TEST(StiffnessSchedule, KappaRampsGeometricallyOnTheClockAlone) {
  StiffnessSchedule s(1e5, 1e4, 10.0, 4.0);
  s.advance(20.0, 1000);
  EXPECT_TRUE(s.ramping(20.0));
  EXPECT_EQ(s.level_at(20.0), 1e4);  // the ramp starts from the previous stage, exactly
  EXPECT_NEAR(s.level_at(22.0), std::sqrt(1e4 * 1e5), 1e-9 * 1e5);  // halfway: the geometric mean
  EXPECT_NEAR(s.level_at(21.0), 1e4 * std::pow(10.0, 0.25), 1e-9 * 1e5);
  EXPECT_FALSE(s.ramping(24.0));
  EXPECT_EQ(s.level_at(24.0), 1e5);
  EXPECT_EQ(s.level_at(1e6), 1e5);
  // A restored schedule (a checkpoint's stages) gives the same levels at the same times.
  StiffnessSchedule again(1e5, 1e4, 10.0, 4.0);
  again.restore(s.stages());
  for (double t : {20.0, 20.5, 21.7, 23.99, 30.0}) EXPECT_EQ(again.level_at(t), s.level_at(t));
  StiffnessSchedule old(1e5, 1e4, 10.0, 4.0);
  old.restore({});  // an old checkpoint without stages: one at the final level
  EXPECT_EQ(old.stages().size(), 1u);
  EXPECT_EQ(old.level_at(0.0), 1e5);
}

TEST(StiffnessSchedule, TheShapeTauIsTauButInAContinuationsStifferStages) {
  const StiffnessSchedule direct(1e5, 0.0, 10.0, 5.0);
  for (double level : {1e3, 1e4, 1e5})
    EXPECT_EQ(direct.shape_relaxation_time(0.05, 0.0, level), 0.05);
  const StiffnessSchedule from_1e4(1e5, 1e4, 10.0, 5.0);            // C τ_s held at its κ0 value
  EXPECT_EQ(from_1e4.shape_relaxation_time(0.05, 0.0, 1e4), 0.05);  // the first stage, bit for bit
  EXPECT_NEAR(from_1e4.shape_relaxation_time(0.05, 0.0, 1e5), 0.005, 1e-15);
  EXPECT_NEAR(from_1e4.shape_relaxation_time(0.05, 0.0, std::sqrt(1e9)), 0.05 / std::sqrt(10.0),
              1e-15);
  EXPECT_EQ(from_1e4.shape_relaxation_time(0.05, 0.02, 1e5), 0.02);  // an explicit value as it is
}

TEST(StiffnessSchedule, JobsAboveThePapersKappaStartFromIt) {
  EXPECT_EQ(default_continuation_start(1e3), 0.0);
  EXPECT_EQ(default_continuation_start(1e4), 0.0);
  EXPECT_EQ(default_continuation_start(1.0001e4), 1e4);
  EXPECT_EQ(default_continuation_start(1e6), 1e4);
}

TEST(StiffnessSchedule, RefusesAContinuationAboveTheFinalLevelOrWithoutAFactor) {
  EXPECT_THROW(StiffnessSchedule(1e4, 2e4, 10.0, 5.0), std::invalid_argument);
  EXPECT_THROW(StiffnessSchedule(1e5, 1e4, 1.0, 5.0), std::invalid_argument);
  EXPECT_NO_THROW(StiffnessSchedule(1e4, 1e4, 10.0, 5.0));  // one stage at the final level
  EXPECT_NO_THROW(StiffnessSchedule(1e4, 0.0, 1.0, 5.0));   // no continuation: no factor needed
}
