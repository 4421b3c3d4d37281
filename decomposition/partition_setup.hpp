// SPDX-License-Identifier: MIT
/// The partition a run asks for, built collectively: "grid" (RankGrid::dims_for: the least cut
/// area) or "metis" (METIS k-way over a block grid of at least one halo per side, weighted by the
/// grains each rank holds now, summed). METIS runs on rank 0 alone — its result must be the same
/// everywhere — and is broadcast. The partition decides the speed, never the results.
#pragma once

#include <memory>
#include <string>

#include "communicator.hpp"
#include "hard_sphere_state.hpp"
#include "partition.hpp"

namespace phistar::decomposition {

/// `kind` "grid" or "metis"; `mine` this rank's share of the grains (reduced positions in a unit
/// box, or positions in mine.box); `halo` the neighbour reach (the largest diameter + the skin);
/// `min_diameter` the smallest over every rank. Throws std::runtime_error on every rank alike when
/// METIS fails (rank 0 says why on stderr). Collective.
std::shared_ptr<const Partition> make_partition(const std::string& kind, const Communicator& comm,
                                                const Vec3& lengths, double halo,
                                                const engine::HardSphereState& mine,
                                                double min_diameter);

}  // namespace phistar::decomposition
