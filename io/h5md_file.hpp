// SPDX-License-Identifier: MIT
/// Hard-sphere states in HDF5 files with the H5MD 1.1 layout: /h5md (version, author, creator),
/// /particles/all/{box, position, velocity, diameter, species, id} as time-independent datasets,
/// /observables/<name> scalars and /parameters/job (the resolved job text), /parameters/{phistar_version, ranks}.
/// Files are written to a temporary name in the target directory and renamed when complete, so a reader never
/// sees a half-written file. Doubles are stored as IEEE binary64, so a read gives back the state bit for bit.
#pragma once

#include <map>
#include <string>

#include "hard_sphere_state.hpp"

namespace phistar::io {

struct SeedFile {
  engine::HardSphereState state;
  std::map<std::string, double> observables;
  std::string job_text;
  int ranks = 1;
};

/// Writes atomically (temporary file + rename). Throws std::runtime_error naming the path on failure.
void write_seed_file(const std::string& path, const SeedFile& f);
/// Reads a file written by write_seed_file. Throws std::runtime_error naming the path and the missing item.
SeedFile read_seed_file(const std::string& path);

/// Throws std::runtime_error with a clear message when a file cannot be created in the directory of `path`.
void check_writable(const std::string& path);

}  // namespace phistar::io
