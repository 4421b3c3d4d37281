// SPDX-License-Identifier: MIT
/// Bond-orientational order of a packing (docs/protocol.md §4): Steinhardt's global Q6 and the
/// fraction of crystal-like grains by ten Wolde–Frenkel connections. Thresholds (documented
/// choices, as in the literature):
///  - bond: two grains closer than r_i + r_j + 0.2 d_min (1.2 d for one size, about the first
///  minimum of g(r));
///  - local q6m(i) = mean of Y6m over i's bonds; a bond is a "connection" when the normalised
///  q̂6(i)·q̂6(j)* > 0.7;
///  - a grain is crystal-like with ≥ 8 connections.
/// FCC: Q6 = 0.5745, every grain crystal-like; random packings: Q6 ~ N_bonds^{−1/2}, crystal-like ≪
/// 1 %. Global sums are fixed point (each bond once, by its lower-gid grain) and counts integers:
/// the same bits on any number of ranks. Needs neighbour lists built with skin ≥ 0.2 *at this
/// state* (DemSystem rebuilds them). Collective.
#pragma once

#include <cstdint>

#include "dem/dem_particles.hpp"
#include "dem/domain.hpp"
#include "dem/neighbour_list.hpp"
#include "dem/periodic_cell.hpp"

namespace phistar::engine::dem {

struct BondOrder {
  static constexpr double kBondMargin = 0.2;  ///< in d_min
  static constexpr double kConnection = 0.7;
  static constexpr int kConnections = 8;
  double q6 = 0.0;  ///< global Q6 over all bonds
  std::int64_t bonds = 0;
  std::int64_t crystal_like = 0;  ///< grains with ≥ kConnections connections
  std::int64_t grains = 0;
  double crystal_fraction() const {
    return grains > 0 ? static_cast<double>(crystal_like) / grains : 0.0;
  }
};

BondOrder bond_order(const DemParticles& p, const PeriodicCell& cell, const NeighbourList& list,
                     Domain& domain);

}  // namespace phistar::engine::dem
