// SPDX-License-Identifier: MIT
/// The only home of raw MPI: a session guard and a thin communicator. Everything here is collective — all ranks
/// of the communicator must call it, in the same order. For now it carries what the seeding stage needs
/// (broadcasting the job and a seeded state from rank 0); the DEM stage adds halo and migration plans beside it.
/// Cost: one MPI_Bcast per call (two for variable-length data: size, then payload).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hard_sphere_state.hpp"

namespace phistar::decomposition {

/// MPI_Init / MPI_Finalize for the lifetime of the object (one per process).
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

/// MPI_COMM_WORLD (or a sub-communicator later) with the collectives phistar uses.
class Communicator {
 public:
  static Communicator world();
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Collective: all ranks must call.
  void barrier() const;
  /// Collective: all ranks must call; `text` on `root` is copied to every rank.
  void broadcast(std::string& text, int root = 0) const;
  /// Collective: all ranks must call; every array of `s` on `root` is copied bit for bit to every rank.
  void broadcast(engine::HardSphereState& s, int root = 0) const;
  /// Collective: all ranks must call; exact integer sum.
  std::int64_t sum(std::int64_t value) const;

 private:
  Communicator(void* comm, int rank, int size) : comm_(comm), rank_(rank), size_(size) {}
  void* comm_;  ///< MPI_Comm, kept opaque so that this header does not pull in mpi.h
  int rank_, size_;
};

}  // namespace phistar::decomposition
