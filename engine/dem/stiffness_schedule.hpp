// SPDX-License-Identifier: MIT
/// The stiffness continuation of the DEM stage (docs/protocol.md §3): the compaction may start at a
/// softer level κ0 and, each time the criteria hold, multiply κ by a factor, the last stage at the
/// law's κ, so that the final state is an equilibrium at the job's stiffness. A jump by 10 at once
/// unloads the whole network (the stress jumps 10×, the cell overshoots) and re-jams it elsewhere:
/// κ rises geometrically over a ramp of fixed duration instead, as a function of the clock alone
/// (a restart recomputes it). Plain data, no MPI: every rank holds the same schedule.
#pragma once

#include <cstdint>
#include <vector>

namespace phistar::engine::dem {

/// One stage of the stiffness continuation: its level κ and when it began.
struct StiffnessStage {
  double level = 0.0;
  double time = 0.0;
  std::uint64_t steps = 0;
  bool operator==(const StiffnessStage&) const = default;
};

/// The policy of job files: above the paper's κ = 1e4 a compaction first reaches an equilibrium at
/// 1e4, then stiffens (3.3–5.4× fewer steps at κ = 1e5 than a direct run, Φ* consistent with it on
/// the series means, each sample its κ = 1e4 Φ* less the elastic change; bench/RESULTS.md,
/// 2026-12-14, eleventh session); at or below it, none (0).
double default_continuation_start(double level);

class StiffnessSchedule {
 public:
  /// `first` 0: one stage at `final_level`. Throws std::invalid_argument for a first level above
  /// the final one, or a factor not above 1 with a continuation.
  StiffnessSchedule(double final_level, double first, double factor, double ramp);

  /// The stages of a saved system (empty: one stage at the final level from t = 0).
  void restore(std::vector<StiffnessStage> stages);
  const std::vector<StiffnessStage>& stages() const { return stages_; }
  double final_level() const { return final_; }

  /// κ at time t: the current stage's, or on the geometric ramp to it from the previous one.
  double level_at(double t) const;
  bool ramping(double t) const { return stages_.size() > 1 && t < stages_.back().time + ramp_; }
  /// An equilibrium was reached at (t, steps): the next stage begins there (true) unless this was
  /// the last (false).
  bool advance(double t, std::uint64_t steps);

  /// The controller's τ for the shape (the deviatoric part of the stress error) at level κ: `set`
  /// when positive; else τ · κ0/κ in the stiffer stages of a continuation from κ0, τ otherwise. A
  /// network follows a change of shape only by rearranging, at rates that do not grow with κ: after
  /// the κ0 equilibrium only the elastic change is left to follow, and C τ_s is held at the first
  /// stage's value (C ∝ κ the affine stiffness).
  double shape_relaxation_time(double tau, double set, double level) const;

 private:
  double final_, first_, factor_, ramp_;
  std::vector<StiffnessStage> stages_;
};

}  // namespace phistar::engine::dem
