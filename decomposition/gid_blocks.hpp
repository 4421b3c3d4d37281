// SPDX-License-Identifier: MIT
/// Outputs in global-id order without gathering them on one rank: the grains (and contacts) move to
/// contiguous gid blocks — rank r of P holds gids [N r / P, N (r + 1) / P) — so that each rank
/// writes one contiguous slice of a file collectively (parallel HDF5). Collective.
#pragma once

#include <cstdint>
#include <vector>

#include "communicator.hpp"
#include "dem/dem_system.hpp"

namespace phistar::decomposition {

/// The block of gids [first, first + count) this rank holds, of `total` grains.
struct GidBlock {
  std::uint64_t first = 0, count = 0, total = 0;
  static GidBlock of(const Communicator& comm, std::uint64_t total);
  /// The block of rank `rank` of `ranks` (what of() gives that rank).
  static GidBlock of_rank(int rank, int ranks, std::uint64_t total);
  /// Rank holding `gid` (gids are 0 … total − 1).
  static int owner(std::int64_t gid, std::uint64_t total, int ranks);
};

/// Records `items` (anything this rank has, each once over all ranks) sent to the rank of
/// `gid(item)`'s block and sorted there by `less`. Throws std::out_of_range for a gid outside [0,
/// total).
template <typename T, typename Gid, typename Less>
std::vector<T> to_gid_blocks(const Communicator& comm, const std::vector<T>& items,
                             std::uint64_t total, Gid gid, Less less);

/// The owned grains of `p`, in this rank's gid block, in gid order (they must be the gids 0 … total
/// − 1).
std::vector<engine::dem::GrainRecord> grains_by_gid_block(const Communicator& comm,
                                                          const engine::dem::DemParticles& p,
                                                          std::uint64_t total);
/// One value per owned grain (owned order) → this rank's block, in gid order.
std::vector<double> values_by_gid_block(const Communicator& comm,
                                        const engine::dem::DemParticles& p,
                                        const std::vector<double>& values, std::uint64_t total);
/// Contacts (each pair once over all ranks) → the block of their lower gid, in (a, b) order;
/// `first` and `all` get this rank's first row and the total count of the concatenation.
std::vector<engine::dem::ContactRecord> contacts_by_gid_block(
    const Communicator& comm, const std::vector<engine::dem::ContactRecord>& contacts,
    std::uint64_t grains, std::uint64_t& first, std::uint64_t& all);

}  // namespace phistar::decomposition

#include "gid_blocks_impl.hpp"
