// SPDX-License-Identifier: MIT
/// The exit statuses of every `phistar` command (README.md): a script that loops over jobs tells a
/// capped sample from bad input from a failure by them.
#pragma once

namespace phistar::app {

enum class ExitStatus : int {
  ok = 0,         ///< done: every sample equilibrated (run), or the command did its work
  failure = 1,    ///< anything else: a blown-up run, an unwritable output, an MPI error
  bad_input = 2,  ///< a bad job file, option, state file or output path; nothing was run
  capped = 3,     ///< some sample stopped at its time cap without equilibrium (outputs written)
};

constexpr int code(ExitStatus s) { return static_cast<int>(s); }

/// The status of several: a failure or bad input wins over a cap, a cap over done.
inline ExitStatus worst(ExitStatus a, ExitStatus b) {
  auto rank = [](ExitStatus s) {
    return s == ExitStatus::ok          ? 0
           : s == ExitStatus::capped    ? 1
           : s == ExitStatus::bad_input ? 2
                                        : 3;
  };
  return rank(a) >= rank(b) ? a : b;
}

}  // namespace phistar::app
