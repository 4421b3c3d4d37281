// SPDX-License-Identifier: MIT
/// The second pass of the force kernel: each owned grain's force as the sum of its pairs' forces,
/// in partner-gid order (−f n on a, +f n on b). The pair loop stores the pairs' forces by component
/// (PairForces); the sums take the owned grains eight at a time (PairSlots' blocks), so eight add
/// chains run side by side, and gather their entries' forces.
#pragma once

#include <cstddef>
#include <vector>

#include "dem/dem_particles.hpp"
#include "dem/neighbour_list.hpp"

namespace phistar::engine::dem {

/// The pairs' forces f·n by component — slot q's in x[q], y[q], z[q] — and one zero slot after the
/// last pair, the entry that pads a block's shorter lists.
struct PairForces {
  std::vector<double> x, y, z;
  /// `pairs` slots, then the zero slot.
  void resize(std::size_t pairs) {
    for (auto* c : {&x, &y, &z}) c->resize(pairs + 1), c->back() = 0.0;
  }
};

/// p.force[i] for every owned grain i: +0 plus its entries' side·f in block order (`slots`'
/// block_entry), one exact ±1 multiplication and one addition per entry and component. Apart pairs
/// and the padding add ±0, which leaves any sum unchanged (it starts at +0). On AVX-512 the eight
/// chains are one vector per component and the forces gathered; elsewhere the portable form.
void sum_grain_forces(const PairSlots& slots, const PairForces& forces, DemParticles& p);
/// The same sums in plain loops (the vectoriser's): the same operations per grain, so the same
/// bits.
void sum_grain_forces_portable(const PairSlots& slots, const PairForces& forces, DemParticles& p);

}  // namespace phistar::engine::dem
