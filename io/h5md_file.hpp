// SPDX-License-Identifier: MIT
/// Grain states (seeds and DEM final states) in HDF5 files with the H5MD 1.1 layout: /h5md
/// (version, author, creator), /particles/all/{box, position, velocity, diameter, species, id} as
/// time-independent datasets, /observables/<name> scalars, /parameters/job (the resolved job text),
/// /parameters/{phistar_version, ranks}, and for final states /contacts/{pairs [Nc][2] (global
/// ids), normal_force [Nc]}; checkpoints add /particles/all/{reduced_position, force, mass} and a
/// /checkpoint group. Files are written to a temporary name in the target directory and renamed
/// when complete, so a reader never sees a half-written file. Doubles are stored as IEEE binary64,
/// so a read gives back the state bit for bit.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "communicator.hpp"
#include "hard_sphere_state.hpp"
#include "provenance.hpp"

namespace phistar::io {

struct StateFile {
  engine::HardSphereState state;
  engine::Vec3 edges{0.0, 0.0,
                     0.0};  ///< orthorhombic cell of a DEM state; all zero: the cube state.box
                            ///< (read_state_file fills it; state.box = edges[0])
  std::vector<std::array<std::int64_t, 2>> contact_pairs;  ///< written when non-empty
  std::vector<double> contact_force;
  std::map<std::string, double> observables;
  /// 1-D observables (final states: force_histogram, g_largest_r, g_largest), /observables/<name>
  /// [n].
  std::map<std::string, std::vector<double>> observable_arrays;
  /// Extra per-grain values written as /particles/all/<name> [N] in the grains' order (final
  /// states: volume_sensitivity; checkpoints: mass). Read back by read_state_rows.
  std::map<std::string, std::vector<double>> grain_values;
  /// Extra per-grain vectors, /particles/all/<name> [N][3] (checkpoints: reduced_position, force).
  std::map<std::string, std::vector<engine::Vec3>> grain_vectors;
  /// /checkpoint/<name> [n]: what a restart needs beyond the grains (written and read only when
  /// non-empty).
  std::map<std::string, std::vector<double>> checkpoint_values;
  std::map<std::string, std::vector<std::int64_t>> checkpoint_integers;
  std::string job_text;
  int ranks = 1;
  /// Written as /parameters/{phistar_version, git_revision, git_dirty, build_flags}: this
  /// program's unless set; what the file says when read ("unknown" for older files).
  Provenance provenance = this_build();
};

/// Several processes writing one file together (parallel HDF5, MPI-IO, collective transfers): each
/// process holds rows [first_row, first_row + state.size()) of the `total_rows` grain rows (the
/// grains in gid order) and rows [first_contact, …) of the contacts; the rest of the file (box,
/// observables, parameters, checkpoint group) is the same on every process and written by the
/// first. Nothing is gathered on one process.
struct FileSlice {
  const decomposition::Communicator* comm = nullptr;  ///< the writers (kept alive by the caller)
  bool first = true;                                  ///< this process writes the shared part
  std::uint64_t first_row = 0, total_rows = 0, first_contact = 0, total_contacts = 0;
};

/// Writes atomically (temporary file + rename). Throws std::runtime_error naming the path on
/// failure. With a slice, collective over its communicator: every process calls it with its rows
/// and the same shared part.
void write_state_file(const std::string& path, const StateFile& f,
                      const FileSlice* slice = nullptr);
/// Reads a file written by write_state_file. Throws std::runtime_error naming the path and the
/// missing item.
StateFile read_state_file(const std::string& path);
/// Grain rows [first_row, first_row + rows) only (every per-grain dataset, no contacts), plus the
/// shared part — for processes that each read their share of a checkpoint. Fills grain_values and
/// grain_vectors with every extra per-grain dataset. Not collective (plain reads).
StateFile read_state_rows(const std::string& path, std::uint64_t first_row, std::uint64_t rows);
/// Number of grain rows of a state file.
std::uint64_t state_file_rows(const std::string& path);
/// The job text (/parameters/job) of a state file alone, nothing validated: which job made it.
std::string read_job_text(const std::string& path);

/// Throws std::runtime_error with a clear message when `path` is a directory, when a file cannot
/// be created in its directory (tried), or when the file system there has fewer than `bytes`
/// bytes free for this user.
void check_writable(const std::string& path, std::uint64_t bytes = 0);

}  // namespace phistar::io
