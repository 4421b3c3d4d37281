// SPDX-License-Identifier: MIT
/// The force criterion of a static equilibrium: the net *elastic* contact force on each
/// non-rattler. The dynamics' net force also holds the contacts' dashpots, c·ḣ: a grain that
/// creeps, its elastic imbalance held up by its own viscous forces, has a small net force and is
/// not at rest. In a static equilibrium the contact forces alone balance on every grain
/// (docs/protocol.md §3).
#pragma once

#include "dem/contact_law.hpp"
#include "dem/contact_network.hpp"
#include "dem/dem_particles.hpp"
#include "dem/equilibrium_criteria.hpp"
#include "dem/periodic_cell.hpp"

namespace phistar::engine::dem {

/// The largest |Σ_j f_el(h_ij) n_ij| over the owned non-rattlers of `net`, each grain's sum over
/// its touching partners in the network's (gid) order — the same bits on any split of the grains
/// over ranks. This rank's value: the caller takes the maximum over ranks.
double max_elastic_imbalance(const DemParticles& p, const PeriodicCell& cell,
                             const ContactNetwork& net, const ContactLaw& law);

}  // namespace phistar::engine::dem
