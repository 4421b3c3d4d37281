// SPDX-License-Identifier: MIT
/// HDF5's error stacks, kept off the terminal. By default HDF5 prints its whole stack to stderr on
/// every failed call: a write onto a full disk gives hundreds of lines. phistar says what failed
/// in one line; once redirect_hdf5_errors() has run, HDF5's stacks are recorded in memory instead,
/// and a writer that fails appends them to hdf5-errors.log beside the file it was writing.
#pragma once

#include <string>

namespace phistar::io {

/// Records HDF5's error stacks instead of printing them (the process's default error stack).
void redirect_hdf5_errors();

/// The stacks recorded since the last call, and clears them (empty: none).
std::string take_hdf5_errors();

/// Appends the recorded stacks to `dir`/hdf5-errors.log; returns the text to add to the one-line
/// message: " (HDF5's error stack: <log>)", or "" when nothing was recorded or it cannot be saved.
std::string save_hdf5_errors(const std::string& dir);

}  // namespace phistar::io
