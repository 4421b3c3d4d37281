// SPDX-License-Identifier: MIT
/// What every state file (seed, final state, checkpoint) must satisfy before a single value of it
/// is used: the engine indexes arrays by species and id and bins space by position, so a foreign
/// or damaged file would otherwise crash it or give silent nonsense. read_state_file and
/// read_state_rows call validate_state on what they read; the checks are those of
/// docs/output-format.md ("What a reader checks").
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace phistar::io {

struct StateFile;

/// A state file that cannot be trusted: the message is "<file>: <dataset>: <what is wrong>".
class InvalidStateFile : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws InvalidStateFile for the first violation found in f, read from `path`, holding grain
/// rows [first_row, first_row + f.state.size()) of `total_rows`:
/// - /parameters/job is a valid job, whose composition has `total_rows` grains;
/// - the three box edges are finite and positive;
/// - positions and velocities are finite, positions within one box length of the box
///   ([−L, 2L) on each axis: readers wrap them into [0, L));
/// - diameters are finite and positive, species in [0, S) for the job's S species, and the
///   per-species counts are the job's (full reads);
/// - ids are in [0, total_rows), unique, and (full reads) every id is present;
/// - every extra per-grain value or vector (checkpoints: mass, reduced position, force) is finite.
void validate_state(const StateFile& f, const std::string& path, std::uint64_t first_row,
                    std::uint64_t total_rows);

}  // namespace phistar::io
