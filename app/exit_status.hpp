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

/// How bad a status is: done < capped < bad input < failure.
constexpr int severity(ExitStatus s) {
  return s == ExitStatus::ok ? 0 : s == ExitStatus::capped ? 1 : s == ExitStatus::bad_input ? 2 : 3;
}
constexpr ExitStatus of_severity(int level) {
  constexpr ExitStatus by_level[] = {ExitStatus::ok, ExitStatus::capped, ExitStatus::bad_input,
                                     ExitStatus::failure};
  return by_level[level];
}

/// The status of several: a failure wins over bad input, bad input over a cap, a cap over done.
constexpr ExitStatus worst(ExitStatus a, ExitStatus b) {
  return severity(a) >= severity(b) ? a : b;
}

}  // namespace phistar::app
