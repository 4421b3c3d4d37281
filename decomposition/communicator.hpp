// SPDX-License-Identifier: MIT
/// The only home of raw MPI: a session guard and a thin communicator. Everything here is collective
/// — all ranks of the communicator must call it, in the same order (except rank()/size()). Payloads
/// of variable structure travel as bytes of trivially copyable records; the caller owns their
/// layout.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "dem/exact_sum.hpp"
#include "hard_sphere_state.hpp"

namespace phistar::decomposition {

/// The transport settings phistar's message sizes want, each unless the environment already sets it
/// (MpiSession applies them before MPI_Init; the user's own value always wins). Open MPI's
/// shared-memory transport (vader) sends messages up to 32 KB eagerly instead of by a rendezvous
/// (its default is 4 KB): the ghost refresh of a few thousand grains per rank is one message of
/// that size per neighbour per step (B10 on 2 ranks −8 %, N = 2916 +8–14 % particle-steps/s;
/// RESULTS.md, ninth session). 32 KB is vader's default fragment size, so no larger buffers are
/// allocated. Open MPI 5.0 renamed vader to sm and reads the vader_ names as aliases of the sm_
/// ones; other MPI libraries ignore the variable. MPI-IO goes through ROMIO rather than OMPIO
/// (communicator.cpp says why).
void set_transport_defaults();

/// MPI_Init / MPI_Finalize for the lifetime of the object (one per process).
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

/// Personalised exchanges in flight (Communicator::start_exchange; one or several): their buffers
/// must stay alive and untouched until finish() returns. Reusable: the next exchanges into the same
/// object allocate nothing.
class PendingExchange {
 public:
  PendingExchange();
  PendingExchange(PendingExchange&&) noexcept;
  PendingExchange& operator=(PendingExchange&&) noexcept;
  ~PendingExchange();  ///< finishes an exchange still in flight (the buffers are about to go)
  /// Waits until every message of the exchange has been sent and received (no-op when none is in
  /// flight).
  void finish();
  /// Lets the messages advance (MPI_Testall) without waiting; true when all are done.
  bool test();

 private:
  friend class Communicator;
  struct Requests;       // MPI_Requests, kept out of this header (no mpi.h here)
  Requests& requests();  ///< made on first use (for Communicator's start_* calls)
  std::unique_ptr<Requests> requests_;
};

/// MPI_COMM_WORLD, MPI_COMM_SELF or a split of one, with the collectives phistar uses.
class Communicator {
 public:
  static Communicator world();
  static Communicator self();
  /// Collective: ranks with the same colour form a new communicator (ordered by their rank here),
  /// freed when its last copy goes (before MPI_Finalize).
  Communicator split(int colour) const;
  /// Collective: the ranks of this communicator that share this rank's memory (its node), ordered
  /// by their rank here.
  Communicator node() const;
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// The MPI_Comm and its ownership, defined in mpi_handle.hpp (which includes mpi.h) for the code
  /// that hands the communicator to an MPI library; opaque here.
  struct Handle;
  const Handle& handle() const { return *handle_; }
  void barrier() const;
  /// Not collective: ends every process of the job (MPI_Abort), for an error only one rank has
  /// seen.
  [[noreturn]] void abort(int code) const;
  /// `text` on `root` is copied to every rank.
  void broadcast(std::string& text, int root = 0) const;
  /// Every array of `s` on `root` is copied bit for bit to every rank.
  void broadcast(engine::HardSphereState& s, int root = 0) const;
  void broadcast(std::span<double> values, int root = 0) const;
  void broadcast(std::span<std::int32_t> values, int root = 0) const;
  /// Exact sums, identical on every rank.
  std::int64_t sum(std::int64_t value) const;
  void sum(std::span<std::int64_t> values) const;  ///< element-wise, in place
  void sum(std::span<engine::dem::FixedPoint> values) const;
  double max(double value) const;
  double min(double value) const;
  bool any(bool value) const;
  /// any() begun without waiting (MPI_Iallreduce): `out` holds the answer once `pending` has
  /// finished; `in` and `out` must stay alive until then. Collective, in the same order as the
  /// other collectives.
  void start_any(const int& in, int& out, PendingExchange& pending) const;
  /// Personalised exchange: send[send_offset[r] .. send_offset[r + 1]) goes to rank r; returns what
  /// every rank sent here, concatenated in rank order, with recv_offset filled (size() + 1
  /// entries).
  std::vector<std::byte> exchange(const std::vector<std::byte>& send,
                                  const std::vector<std::size_t>& send_offset,
                                  std::vector<std::size_t>& recv_offset) const;
  /// Exchange with counts known on both sides (the ghost refresh): recv must already have the right
  /// size.
  void exchange(const std::vector<std::byte>& send, const std::vector<std::size_t>& send_offset,
                std::vector<std::byte>& recv, const std::vector<std::size_t>& recv_offset) const;
  /// The same exchange begun without waiting: point-to-point messages to and from the ranks with
  /// data only (a rank's cost follows its neighbours, not the rank count), so that work that does
  /// not read `recv` can run while they travel. Not collective: the ranks that exchange data must
  /// start matching exchanges (same order of calls between any two ranks). The messages join those
  /// already in `pending`; its finish() waits for all.
  void start_exchange(std::span<const std::byte> send, const std::vector<std::size_t>& send_offset,
                      std::span<std::byte> recv, const std::vector<std::size_t>& recv_offset,
                      PendingExchange& pending) const;
  /// Concatenation of every rank's values, in rank order, on every rank.
  std::vector<double> allgather(const std::vector<double>& mine) const;
  /// Concatenation on `root` of every rank's bytes, in rank order (empty elsewhere).
  std::vector<std::byte> gather(const std::vector<std::byte>& mine, int root = 0) const;

 private:
  Communicator(std::shared_ptr<const Handle> handle, int rank, int size)
      : handle_(std::move(handle)), rank_(rank), size_(size) {}
  std::shared_ptr<const Handle> handle_;
  int rank_, size_;
};

}  // namespace phistar::decomposition
