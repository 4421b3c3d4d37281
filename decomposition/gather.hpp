// SPDX-License-Identifier: MIT
/// Collecting a distributed DEM state on the first rank, in global-id order — for tests and
/// benchmarks that need the whole state in one place (outputs do not: they write gid blocks
/// collectively, gid_blocks.hpp). Collective.
#pragma once

#include <vector>

#include "communicator.hpp"
#include "dem/dem_system.hpp"
#include "hard_sphere_state.hpp"

namespace phistar::decomposition {

/// Every grain in gid order on rank 0 (positions in real units, box = first cell length); empty
/// elsewhere.
engine::HardSphereState gather_state(const Communicator& comm, const engine::dem::DemSystem& dem);

}  // namespace phistar::decomposition
