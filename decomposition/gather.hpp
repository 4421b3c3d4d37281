// SPDX-License-Identifier: MIT
/// Collecting a distributed DEM state on the first rank, in global-id order, for output (parallel HDF5 writes
/// replace this in issue #6). Collective.
#pragma once

#include <vector>

#include "communicator.hpp"
#include "dem/dem_system.hpp"
#include "hard_sphere_state.hpp"

namespace phistar::decomposition {

/// Every grain in gid order on rank 0 (positions in real units, box = first cell length); empty elsewhere.
engine::HardSphereState gather_state(const Communicator& comm, const engine::dem::DemSystem& dem);
/// One value per owned grain (in owned order) → all values in gid order on rank 0; empty elsewhere.
std::vector<double> gather_values(const Communicator& comm, const engine::dem::DemSystem& dem,
                                  const std::vector<double>& values);
/// Every touching pair once, in (a, b) order, on rank 0; empty elsewhere.
std::vector<engine::dem::ContactRecord> gather_contacts(const Communicator& comm, engine::dem::DemSystem& dem);

}  // namespace phistar::decomposition
