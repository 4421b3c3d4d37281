// SPDX-License-Identifier: MIT
/// Grains of the DEM stage, structure of arrays: owned grains first, ghosts (periodic or remote images, filled by
/// decomposition/) after. A grain is named by its 64-bit global id forever; its local index is unstable.
/// Positions are reduced coordinates in the PeriodicCell; velocities u are peculiar (relative to the affine
/// motion of the deforming cell), in real units.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/periodic_cell.hpp"
#include "hard_sphere_state.hpp"

namespace phistar::engine::dem {

struct DemParticles {
  std::vector<Vec3> s;  ///< reduced positions in [0, 1)³
  std::vector<Vec3> u;  ///< peculiar velocities
  std::vector<Vec3> force;
  std::vector<double> radius, mass;
  std::vector<std::int64_t> gid;
  std::vector<std::int32_t> species;
  std::size_t owned = 0;  ///< grains [0, owned) are owned, the rest ghosts

  std::size_t size() const { return s.size(); }
};

/// Owned grains and cubic cell from a seeded hard-sphere state (units of PROTOCOL.md §3, masses ∝ d³).
DemParticles particles_from(const HardSphereState& state, PeriodicCell& cell);

}  // namespace phistar::engine::dem
