// SPDX-License-Identifier: MIT
#include "ls/seeding.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "ls/placement.hpp"
#include "rng.hpp"

namespace phistar::engine {

namespace {

/// Z is measured over the last 1 % of the growth (in s, the diameter scale), or over the second
/// half of a mixing run (the first half lets a lattice melt).
constexpr double kGrowthWindow = 0.01;

struct Agitated {
  HardSphereState state;
  double phi, ncoll, z;
  EdmdCounters counters;
  double seconds;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Agitated agitate(const HardSphereState& start, const SeedSpec& spec, double gamma, int run) {
  const auto t0 = std::chrono::steady_clock::now();
  EventDrivenMd md(start, spec.edmd);
  if (spec.progress)
    md.set_progress(
        [&] {
          spec.progress({spec.mode == AgitationMode::mix ? "mixing" : "growth", run,
                         md.packing_fraction(), md.collisions(), 0, seconds_since(t0)});
        },
        spec.progress_seconds);
  const auto n = static_cast<double>(start.size());
  if (spec.mode == AgitationMode::mix) {
    const auto total = static_cast<std::uint64_t>(std::llround(spec.collisions_per_grain * n));
    md.run_collisions(total / 2);
    md.reset_virial();
    md.run_collisions(total - total / 2);
  } else {
    md.set_growth_rate(gamma);
    const double phi_start = md.packing_fraction();
    const double ratio = std::cbrt(phi_start / spec.phi1);  // s0 / s1
    const double s_window = ratio + (1.0 - kGrowthWindow) * (1.0 - ratio);
    md.grow_to(spec.phi1 * s_window * s_window * s_window);
    md.reset_virial();
    md.grow_to(spec.phi1);
  }
  Agitated a{
      md.state(),    md.packing_fraction(), md.collisions_per_particle(), md.reduced_pressure(),
      md.counters(), seconds_since(t0)};
  return a;
}

}  // namespace

HardSphereState place(const SeedSpec& spec) {
  Rng rng(spec.seed, spec.stream);
  const auto t0 = std::chrono::steady_clock::now();
  std::function<void(std::size_t, std::uint64_t)> progress;
  if (spec.progress)
    progress = [&](std::size_t placed, std::uint64_t failed) {
      spec.progress({"placement", 0, spec.phi0, placed, failed, seconds_since(t0)});
    };
  HardSphereState s = spec.placement == PlacementKind::fcc
                          ? place_fcc(spec.composition, spec.phi0)
                          : place_random(spec.composition, spec.phi0, rng, spec.max_failures,
                                         progress, spec.progress_seconds);
  assign_velocities(s, rng, spec.edmd.masses);
  return s;
}

SeedReport run_seeding(const SeedSpec& spec) {
  const HardSphereState start = place(spec);
  if (spec.mode == AgitationMode::grow && !(spec.phi1 > spec.phi0))
    throw std::invalid_argument("growth needs phi1 > phi0");
  SeedReport r;
  Agitated best;
  if (spec.mode == AgitationMode::mix || spec.growth_rate > 0.0) {
    best = agitate(start, spec, spec.growth_rate, 1);
    r.growth_rate = spec.mode == AgitationMode::mix ? 0.0 : spec.growth_rate;
  } else {
    const double target = spec.collisions_per_grain;
    double gamma = spec.first_guess_c / target;
    double best_error = INFINITY;
    double prev_gamma = 0.0, prev_n = 0.0;
    r.iterations = 0;
    for (int it = 0; it < spec.max_iterations; ++it) {
      ++r.iterations;
      Agitated a;
      try {
        a = agitate(start, spec, gamma, it + 1);
      } catch (const JammedError&) {
        // Too fast to reach Φ1 at all: slower growth packs denser before jamming.
        if (it + 1 == spec.max_iterations && best_error == INFINITY) throw;
        gamma /= 3.0;
        continue;
      }
      const double n = a.ncoll;
      const double error = std::abs(n / target - 1.0);
      if (error < best_error) best_error = error, best = std::move(a), r.growth_rate = gamma;
      if (error <= spec.target_tolerance) break;
      // n ≈ c·γ^(−α): α = 1 at first, then the slope measured between the last two runs (secant in
      // log–log).
      double alpha = 1.0;
      if (prev_gamma > 0.0 && prev_gamma != gamma && prev_n > 0.0 && n > 0.0) {
        const double measured = -std::log(n / prev_n) / std::log(gamma / prev_gamma);
        if (measured > 0.2 && measured < 5.0) alpha = measured;
      }
      prev_gamma = gamma, prev_n = n;
      gamma *= std::pow(n / target, 1.0 / alpha);
    }
    r.target_missed = !(best_error <= spec.target_tolerance);
  }
  // Units of docs/protocol.md §3: smallest diameter 1, kT = 1 for the small-grain mass.
  double dmin = best.state.diameter[0];
  for (double d : best.state.diameter) dmin = std::min(dmin, d);
  best.state.scale_lengths(1.0 / dmin);
  const auto m = best.state.masses(spec.edmd.masses);
  double twice_ke = 0.0;
  for (std::size_t i = 0; i < best.state.size(); ++i)
    for (double v : best.state.velocity[i]) twice_ke += m[i] * v * v;
  const double f = std::sqrt(3.0 * static_cast<double>(best.state.size()) / twice_ke);
  for (auto& v : best.state.velocity)
    for (double& c : v) c *= f;
  r.state = std::move(best.state);
  r.packing_fraction = best.phi;
  r.collisions_per_particle = best.ncoll;
  r.reduced_pressure = best.z;
  r.counters = best.counters;
  r.agitation_seconds = best.seconds;
  return r;
}

}  // namespace phistar::engine
