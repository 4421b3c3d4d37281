// SPDX-License-Identifier: MIT
/// `phistar stats FINAL.h5 [-o STATS.json]` (alone or under mpirun): recomputes the contact-network
/// statistics of a saved DEM state — the forces come from the positions, velocities and the contact
/// law of the job stored in the file, with the cell's last strain rates (observables
/// strain_rate_1…3) — and prints them (and writes them as JSON). The same bits on any number of
/// ranks; the same counts as the run's result.json and force moments equal to round-off (positions
/// are stored as s·L and read back divided by L). Collective: every rank calls it (MPI initialised
/// by the caller).
#pragma once

#include <string>

namespace phistar::app {

/// Exit status: 0 done, 2 bad input (file unreadable, no job, not a DEM state), 1 other failure.
int stats_command(const std::string& state_path, const std::string& json_path);

}  // namespace phistar::app
