// SPDX-License-Identifier: MIT
#include "dem/stiffness_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace phistar::engine::dem {

namespace {
/// The paper's stiffness level, above which a job's compaction starts with a continuation from it.
constexpr double kDirectStiffnessLimit = 1e4;
}  // namespace

double default_continuation_start(double level) {
  return level > kDirectStiffnessLimit ? kDirectStiffnessLimit : 0.0;
}

StiffnessSchedule::StiffnessSchedule(double final_level, double first, double factor, double ramp)
    : final_(final_level), first_(first), factor_(factor), ramp_(ramp) {
  if (first > 0.0 && !(factor > 1.0))
    throw std::invalid_argument("DEM stage: the stiffness continuation needs a factor above 1");
  if (first > final_level)
    throw std::invalid_argument(
        "DEM stage: the stiffness continuation starts above the contact law's stiffness level");
  stages_ = {{first > 0.0 ? std::min(first, final_level) : final_level, 0.0, 0}};
}

void StiffnessSchedule::restore(std::vector<StiffnessStage> stages) {
  stages_ = std::move(stages);
  if (stages_.empty()) stages_.push_back({final_, 0.0, 0});
}

double StiffnessSchedule::level_at(double t) const {
  const StiffnessStage& now = stages_.back();
  if (!ramping(t)) return now.level;
  const double before = stages_[stages_.size() - 2].level;
  return before * std::pow(now.level / before, (t - now.time) / ramp_);
}

bool StiffnessSchedule::advance(double t, std::uint64_t steps) {
  if (!(stages_.back().level < final_)) return false;
  stages_.push_back({std::min(final_, stages_.back().level * factor_), t, steps});
  return true;
}

double StiffnessSchedule::shape_relaxation_time(double tau, double set, double level) const {
  if (set > 0.0) return set;
  return first_ > 0.0 && level > first_ ? tau * (first_ / level) : tau;
}

}  // namespace phistar::engine::dem
