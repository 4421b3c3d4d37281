// SPDX-License-Identifier: MIT
/// The force-carrying contact network of a DEM state: touching pairs (overlap h > 0) of the owned
/// grains, and the rattlers — grains with fewer than 4 contacts among non-rattlers, removed until
/// none is left (docs/protocol.md §4). That set is the complement of the network's 4-core, which is
/// unique, so neither the order of removal nor the split of the grains over ranks changes it: each
/// rank sweeps its grains, the ghosts' flags are refreshed, and the sweeps repeat until no rank
/// changes (a removal can make a rattler of a grain on another rank). Collective (Domain calls).
#pragma once

#include <cstdint>
#include <vector>

#include "dem/dem_particles.hpp"
#include "dem/domain.hpp"
#include "dem/neighbour_list.hpp"
#include "dem/periodic_cell.hpp"

namespace phistar::engine::dem {

struct ContactNetwork {
  std::vector<std::size_t>
      offset;  ///< owned grain i touches partner[offset[i] .. offset[i + 1]) (gid order)
  std::vector<std::uint32_t> partner;  ///< local indices (owned or ghost)
  std::vector<std::int32_t> rattler;   ///< 1 for rattlers, over owned grains and ghosts
  std::size_t begin(std::size_t i) const { return offset[i]; }
  std::size_t end(std::size_t i) const { return offset[i + 1]; }
};

ContactNetwork find_contact_network(const DemParticles& p, const PeriodicCell& cell,
                                    const NeighbourList& list, Domain& domain);

}  // namespace phistar::engine::dem
