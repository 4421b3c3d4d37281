// SPDX-License-Identifier: MIT
/// `phistar stats FINAL.h5 [-o STATS.json]` (alone or under mpirun): recomputes the contact-network statistics
/// of a saved DEM state — the forces come from the positions, velocities and the contact law of the job stored
/// in the file — and prints them (and writes them as JSON). The same bits on any number of ranks; the same
/// counts as the run's result.json, and force moments equal to the run's up to the viscous force of the cell's
/// last strain rate, which the file does not hold (stats takes the cell at rest: ~1e−6 relative at the default
/// tolerances). Collective: every rank calls it (MPI initialised by the caller).
#pragma once

#include <string>

namespace phistar::app {

/// Exit status: 0 done, 2 bad input (file unreadable, no job, not a DEM state), 1 other failure.
int stats_command(const std::string& state_path, const std::string& json_path);

}  // namespace phistar::app
