// SPDX-License-Identifier: MIT
/// Storage order of the owned grains: along a Morton (Z-order) curve of their reduced positions, so
/// that grains close in space are close in memory and a grain's neighbours are mostly in cache when
/// the force kernel reads them. Results never depend on it: pairs and per-grain sums are ordered by
/// global id and the global sums are exact (exact_sum.hpp), so any permutation of the local storage
/// gives the same bits.
#pragma once

#include <cstdint>

#include "dem/dem_particles.hpp"

namespace phistar::engine::dem {

/// Drops the ghosts and reorders the owned grains by Morton key (ties by gid, so the order is
/// unique).
void sort_spatially(DemParticles& p);

}  // namespace phistar::engine::dem
