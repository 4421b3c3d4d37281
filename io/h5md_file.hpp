// SPDX-License-Identifier: MIT
/// Grain states (seeds and DEM final states) in HDF5 files with the H5MD 1.1 layout: /h5md (version, author,
/// creator), /particles/all/{box, position, velocity, diameter, species, id} as time-independent datasets,
/// /observables/<name> scalars, /parameters/job (the resolved job text), /parameters/{phistar_version, ranks},
/// and for final states /contacts/{pairs [Nc][2] (global ids), normal_force [Nc]}.
/// Files are written to a temporary name in the target directory and renamed when complete, so a reader never
/// sees a half-written file. Doubles are stored as IEEE binary64, so a read gives back the state bit for bit.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "hard_sphere_state.hpp"

namespace phistar::io {

struct StateFile {
  engine::HardSphereState state;
  engine::Vec3 edges{0.0, 0.0, 0.0};  ///< orthorhombic cell of a DEM state; all zero: the cube state.box
                                      ///< (read_state_file fills it; state.box = edges[0])
  std::vector<std::array<std::int64_t, 2>> contact_pairs;  ///< written when non-empty
  std::vector<double> contact_force;
  std::map<std::string, double> observables;
  /// 1-D observables (final states: force_histogram, g_largest_r, g_largest), /observables/<name> [n].
  std::map<std::string, std::vector<double>> observable_arrays;
  /// Extra per-grain values written as /particles/all/<name> [N] in the grains' order (final states:
  /// volume_sensitivity). Not read back by read_state_file.
  std::map<std::string, std::vector<double>> grain_values;
  std::string job_text;
  int ranks = 1;
};

/// Writes atomically (temporary file + rename). Throws std::runtime_error naming the path on failure.
void write_state_file(const std::string& path, const StateFile& f);
/// Reads a file written by write_state_file. Throws std::runtime_error naming the path and the missing item.
StateFile read_state_file(const std::string& path);

/// Throws std::runtime_error with a clear message when a file cannot be created in the directory of `path`.
void check_writable(const std::string& path);

}  // namespace phistar::io
