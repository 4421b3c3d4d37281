// SPDX-License-Identifier: MIT
/// Initial placement (docs/protocol.md §2 stage 1): random sequential addition (RSA) or an FCC
/// lattice, plus Maxwell–Boltzmann velocities at kT = 1 with zero total momentum. RSA places the
/// largest species first (small grains fill the gaps; the reverse order fails much earlier), tries
/// uniform positions against a cell grid sized by the largest diameter, and gives up after a
/// bounded number of consecutive failures — RSA jams near Φ ≈ 0.38 for one size, so a high Φ0 is an
/// input error, not a hang.
#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

#include "composition.hpp"
#include "hard_sphere_state.hpp"
#include "rng.hpp"

namespace phistar::engine {

/// Thrown when the requested placement cannot be made (Φ0 unreachable, N not 4n³ for FCC, …).
class PlacementError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Box edge L for which the composition fills volume fraction phi.
double box_for_packing_fraction(const Composition& c, double phi);

/// RSA at packing fraction phi; fails after max_failures consecutive rejected tries for one grain.
/// `progress` (if set) is called about every `progress_seconds` of wall time with the grains
/// placed and the failed tries so far.
HardSphereState place_random(
    const Composition& c, double phi, Rng& rng, std::int64_t max_failures,
    const std::function<void(std::size_t placed, std::uint64_t failed)>& progress = {},
    double progress_seconds = 10.0);

/// FCC lattice of one species with N = 4n³ sites at packing fraction phi ≤ π/(3√2).
HardSphereState place_fcc(const Composition& c, double phi);

/// Maxwell–Boltzmann velocities for the masses of `law`, total momentum zero, kT = Σ m v² / (3N) =
/// 1 exactly.
void assign_velocities(HardSphereState& s, Rng& rng, MassLaw law = MassLaw::volume);

}  // namespace phistar::engine
