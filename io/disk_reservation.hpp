// SPDX-License-Identifier: MIT
/// Disk blocks reserved for a state file before HDF5 fills it. A write that fails for want of room
/// inside HDF5 1.10 leaves a file that cannot be closed: its identifier outlives the freed file
/// object and the library crashes when it shuts down at MPI_Finalize (fixed upstream in 1.14.1,
/// HDFFV-11052). With the whole file's blocks reserved just after it is created, a disk that fills
/// during the write fails the reservation instead, cleanly, before any data is written.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace phistar::io {

/// A file could not have its room reserved; thrown on every writer of the file alike.
struct NoRoomError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Reserves the disk blocks of bytes [offset, offset + bytes) of the file at `path` (already
/// created) without changing its size (fallocate, FALLOC_FL_KEEP_SIZE). Returns "" when reserved,
/// or when the file system cannot reserve (nothing is promised then); otherwise, for a lack of
/// room or a quota, why ("no room on the disk for its 0.6 MB (No space left on device)"). A
/// failed reservation may hold part of the blocks: release_file_space gives them back.
std::string reserve_file_space(const std::string& path, std::uint64_t offset, std::uint64_t bytes);

/// Gives back the reserved blocks beyond the end of the finished file (a truncation to its own
/// size). Errors are ignored: the file is whole either way.
void release_file_space(const std::string& path);

}  // namespace phistar::io
