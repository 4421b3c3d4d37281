// SPDX-License-Identifier: MIT
/// `phistar export STATE.h5 --format xyz|lammps-data -o FILE`: a state file (seed, final state or
/// checkpoint) for OVITO and friends. Extended XYZ: one frame, `Lattice` of the orthorhombic cell,
/// `pbc="T T T"`, `Properties=species:I:1:pos:R:3:radius:R:1:id:I:1:velo:R:3`, the observables as
/// key=value pairs. LAMMPS data: `atom_style sphere` (atom-ID type diameter density x y z), type =
/// species + 1, density from masses ∝ d³ with the smallest grain's mass 1, velocities in a
/// Velocities section. Numbers are written with 17 significant digits, so reading them back gives
/// the same doubles. Serial.
#pragma once

#include <string>

namespace phistar::app {

/// Exit status: 0 done, 2 bad input (unreadable file, unknown format, unwritable output), 1 other
/// failure.
int export_command(const std::string& state_path, const std::string& format,
                   const std::string& output);

}  // namespace phistar::app
