// SPDX-License-Identifier: MIT
/// METIS k-way partition of the cell's block grid: each block is a graph vertex weighted by its
/// estimated work, linked to its 26 periodic neighbours (the halo traffic of a cut is roughly the
/// number of cut links). Deterministic: METIS runs with a fixed seed, on the caller's rank only;
/// broadcast the result.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "hard_sphere_state.hpp"
#include "partition.hpp"

namespace phistar::decomposition {

/// Blocks per axis for a cell of these lengths: as many as fit with a side ≥ `min_side` (the halo
/// width, so a grain's ghosts come from its block's neighbours), at most 32 per axis.
std::array<int, 3> block_grid(const Vec3& lengths, double min_side);

/// Work estimate per block: Σ over its grains of (d / d_min)², the relative number of neighbours a
/// grain of diameter d has in a dense packing (its surface), plus 1 for its own integration.
/// `d_min` 0: the state's smallest diameter (give the global one when `state` is a share of the
/// grains).
std::vector<std::int64_t> block_work(const engine::HardSphereState& state,
                                     const std::array<int, 3>& blocks, double d_min = 0.0);

/// Partitions the block grid into `ranks` parts balancing `work` (load imbalance tolerance 3 %).
BlockPartition metis_partition(const std::array<int, 3>& blocks,
                               const std::vector<std::int64_t>& work, int ranks);

}  // namespace phistar::decomposition
