// SPDX-License-Identifier: MIT
/// The seeding stage end to end (docs/protocol.md §2, stages 1–2): placement, then agitation by
/// elastic event-driven dynamics — mixing at fixed Φ for a number of collisions per grain, or
/// Lubachevsky–Stillinger growth from Φ0 to exactly Φ1 at a growth rate γ, or LS growth whose γ is
/// chosen to land on a target number of collisions.
///
/// Choosing γ: n_coll ≈ c/γ (c ≈ 5 for growth to Φ ≈ 0.6–0.7). We start from γ = c/n_target, then
/// iterate γ ← γ · n_achieved / n_target (n ∝ 1/γ) from the *same* placement until n lands within
/// the tolerance or the iteration cap; the run closest to the target is kept and its γ reported.
/// Typically 2–4 runs. The result is in the units of docs/protocol.md §3: smallest diameter 1, kT =
/// 1 with m_min = 1.
#pragma once

#include <cstdint>
#include <functional>

#include "composition.hpp"
#include "hard_sphere_state.hpp"
#include "ls/event_driven.hpp"

namespace phistar::engine {

enum class PlacementKind { random, fcc };
enum class AgitationMode { mix, grow };

/// Where a long seeding stage is, for a progress line (SeedSpec::progress).
struct SeedProgress {
  const char* phase;        ///< "placement", "growth" or "mixing"
  int run = 0;              ///< agitation run (1, 2, … in a collision-target search)
  double phi = 0.0;         ///< packing fraction now
  std::uint64_t done = 0;   ///< grains placed, or collisions so far in this run
  std::uint64_t tries = 0;  ///< placement: failed attempts so far
  double seconds = 0.0;     ///< wall time of this phase so far
};

struct SeedSpec {
  Composition composition;
  std::uint64_t seed = 1;
  std::uint64_t stream = 0;  ///< sample index: independent streams from one job seed
  PlacementKind placement = PlacementKind::random;
  double phi0 = 0.05;
  std::int64_t max_failures = 1000000;
  AgitationMode mode = AgitationMode::grow;
  double phi1 = 0.6;                  ///< grow: final packing fraction
  double growth_rate = 0.0;           ///< grow: γ; 0 = choose it from collisions_per_grain
  double collisions_per_grain = 0.0;  ///< mix: run length; grow with γ = 0: the target
  double target_tolerance = 0.05;     ///< relative tolerance on the collision target
  int max_iterations = 6;
  /// The search's first γ is first_guess_c / collisions_per_grain: c = γ · n_coll is nearly a
  /// constant of the composition, Φ1 and target (within a series of samples to ≈ 1 %; 2.5–6.4 over
  /// the paper's series).
  double first_guess_c = 5.0;
  EdmdOptions edmd;
  /// Called about every progress_seconds of wall time in each phase (none when empty); it must not
  /// change anything (the stage's result does not depend on it).
  std::function<void(const SeedProgress&)> progress;
  double progress_seconds = 10.0;
};

struct SeedReport {
  HardSphereState state;
  double packing_fraction = 0.0;
  double collisions_per_particle = 0.0;
  double reduced_pressure =
      0.0;                   ///< collision-virial Z over the measuring window (see seeding.cpp)
  double growth_rate = 0.0;  ///< γ used (0 for mixing)
  int iterations = 1;        ///< agitation runs made (>1 when γ was chosen for a target)
  /// A collision-target search that ended without a run within target_tolerance: the run kept is
  /// the closest one (collisions_per_particle says how close).
  bool target_missed = false;
  EdmdCounters counters;           ///< of the kept run
  double agitation_seconds = 0.0;  ///< wall time of the kept run's agitation
};

/// Places the grains (throws PlacementError when impossible) and agitates them as the spec says;
/// throws JammedError when the growth cannot reach Φ1 (in target mode: only if every rate tried
/// jams).
SeedReport run_seeding(const SeedSpec& spec);

/// Placement only: the state agitation starts from (velocities at kT = 1).
HardSphereState place(const SeedSpec& spec);

}  // namespace phistar::engine
