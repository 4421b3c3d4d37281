// SPDX-License-Identifier: MIT
/// The pattern of every serial step of a parallel command: rank 0 tries it, an exception there is
/// printed as one "error: …" line and becomes a status, and every rank goes on (or stops) with
/// rank 0's status. Collective.
#pragma once

#include <cstdint>
#include <cstdio>
#include <exception>
#include <span>
#include <type_traits>

#include "communicator.hpp"
#include "exit_status.hpp"

namespace phistar::app {

/// Rank 0's status, on every rank.
inline ExitStatus shared_status(const decomposition::Communicator& comm, ExitStatus status) {
  std::int32_t s = code(status);
  comm.broadcast(std::span<std::int32_t>(&s, 1));
  return static_cast<ExitStatus>(s);
}

/// Rank 0's yes or no, on every rank.
inline bool shared_flag(const decomposition::Communicator& comm, bool flag) {
  std::int32_t f = flag ? 1 : 0;
  comm.broadcast(std::span<std::int32_t>(&f, 1));
  return f != 0;
}

/// Runs `attempt` (returning nothing, or an ExitStatus) on rank 0; an exception there gives
/// `on_error`. Every rank returns rank 0's status.
template <typename Attempt>
ExitStatus rank0_try(const decomposition::Communicator& comm, Attempt&& attempt,
                     ExitStatus on_error = ExitStatus::bad_input) {
  ExitStatus status = ExitStatus::ok;
  if (comm.rank() == 0) {
    try {
      if constexpr (std::is_same_v<decltype(attempt()), ExitStatus>)
        status = attempt();
      else
        attempt();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      status = on_error;
    }
  }
  return shared_status(comm, status);
}

}  // namespace phistar::app
