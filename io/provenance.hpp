// SPDX-License-Identifier: MIT
/// Which code made an output: the version, the git revision of the source tree it was built from
/// (and whether its tracked files differed from that revision), and the build flags. Every state
/// file, trajectory, result.json and table carries it, and the progress header prints it. Reading
/// never depends on it: a file made by another revision is read like any other.
#pragma once

#include <string>

namespace phistar::io {

struct Provenance {
  std::string version = "unknown";   ///< the project version (CMake's project())
  std::string revision = "unknown";  ///< git commit (40 hex digits), or "unknown"
  bool dirty = false;                ///< the tracked files differed from the revision
  std::string build_flags;           ///< compiler, build type, optimisation and target flags
};

/// This program's (generated at build time from the source tree's git state).
const Provenance& this_build();

/// "0.1.0, git 1a2b3c4d5e6f (dirty)" — the revision shortened to 12 digits.
std::string describe(const Provenance& p);

}  // namespace phistar::io
