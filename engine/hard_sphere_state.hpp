// SPDX-License-Identifier: MIT
/// A hard-sphere configuration in a periodic cubic box: what the seeding stage produces and the DEM
/// stage consumes. Lengths are in units of the smallest diameter once seeding is done (d = 1),
/// velocities in units of sqrt(kT/m) of the smallest grain (kT = 1). Positions are wrapped into [0,
/// L).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace phistar::engine {

using Vec3 = std::array<double, 3>;
// The DEM kernels (contact forces, list staleness) read std::vector<Vec3> as flat arrays of
// doubles.
static_assert(sizeof(Vec3) == 3 * sizeof(double),
              "Vec3 arrays must be contiguous triples of doubles");

/// The masses of the event-driven stage: ∝ d³ (one material, the DEM's law) or all equal, as in
/// many Lubachevsky–Stillinger codes (docs/protocol.md §2). The DEM stage always uses ∝ d³.
enum class MassLaw { volume, equal };

struct HardSphereState {
  double box = 0.0;  ///< edge L of the cubic periodic cell
  std::vector<Vec3> position;
  std::vector<Vec3> velocity;
  std::vector<double> diameter;
  std::vector<std::int32_t> species;  ///< 0 = smallest
  std::vector<std::int64_t> id;       ///< global ids 0..N-1, kept forever

  std::size_t size() const { return position.size(); }
  double packing_fraction() const;
  /// Mass of grain i: (d_i / d_min)³, d_min the smallest diameter present; 1 for every grain
  /// under MassLaw::equal.
  std::vector<double> masses(MassLaw law = MassLaw::volume) const;
  /// Multiplies every length (box, positions, diameters) by f.
  void scale_lengths(double f);
};

}  // namespace phistar::engine
