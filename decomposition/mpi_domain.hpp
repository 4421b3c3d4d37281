// SPDX-License-Identifier: MIT
/// The DEM stage's Domain on MPI: grains owned by position (a Partition); migration and the ghost
/// plan move byte records, the per-step refresh moves positions and velocities. redistribute() =
/// migration (every grain to its owner) + a new ghost plan (for each owned grain, the ranks whose
/// region is within its radius + reach); a refresh replays the plan with fresh positions and
/// velocities. Cost per refresh: 48 bytes per ghost in two nonblocking messages (positions,
/// velocities) to and from each rank that shares ghosts with this one, received straight into the
/// ghosts' arrays (started by start_refresh(), waited for by finish_refresh(): the caller computes
/// in between); per redistribute: two exchanges (migration, ghosts), each an MPI_Alltoall of counts
/// and an MPI_Alltoallv, plus a pass over the owned grains. Counts are in bytes as int: one
/// exchange is limited to 2 GiB (~26 M grains scattered from rank 0).
#pragma once

#include <memory>
#include <vector>

#include "communicator.hpp"
#include "dem/domain.hpp"
#include "partition.hpp"

namespace phistar::decomposition {

class MpiDomain final : public engine::dem::Domain {
 public:
  MpiDomain(Communicator comm, std::shared_ptr<const Partition> partition);

  void redistribute(engine::dem::DemParticles& p, const engine::dem::PeriodicCell& cell,
                    double reach) override;
  void start_refresh(engine::dem::DemParticles& p) override;
  void finish_refresh(engine::dem::DemParticles& p) override;
  void progress_refresh() override { refresh_.test(); }
  void forward(std::vector<std::int32_t>& values) override;
  void forward(std::vector<double>& values, std::size_t width) override;
  void sum(std::span<engine::dem::FixedPoint> values) override { comm_.sum(values); }
  std::int64_t sum(std::int64_t value) override { return comm_.sum(value); }
  double max(double value) override { return comm_.max(value); }
  double min(double value) override { return comm_.min(value); }
  bool any(bool value) override { return comm_.any(value); }
  void start_any(bool value) override { any_in_ = value, comm_.start_any(any_in_, any_out_, any_); }
  bool finish_any() override { return any_.finish(), any_out_ != 0; }
  std::vector<double> allgather(const std::vector<double>& mine) override {
    return comm_.allgather(mine);
  }
  void broadcast(std::span<double> values) override { comm_.broadcast(values, 0); }
  int rank() const override { return comm_.rank(); }
  int ranks() const override { return comm_.size(); }

  const Communicator& communicator() const { return comm_; }
  const Partition& partition() const { return *partition_; }

 private:
  template <typename T>
  void forward_values(std::vector<T>& values, std::size_t width);

  Communicator comm_;
  std::shared_ptr<const Partition> partition_;
  std::vector<std::uint32_t> send_index_;  ///< owned grains to copy, grouped by destination rank
  std::vector<std::size_t> send_offset_;   ///< per rank, into send_index_ (size + 1)
  std::vector<std::size_t> recv_offset_;   ///< per rank, ghosts received (size + 1)
  std::vector<std::size_t> send_vec3_bytes_,
      recv_vec3_bytes_;  ///< the two offsets × sizeof(Vec3), for the refresh
  std::size_t first_ghost_ = 0;
  std::vector<engine::Vec3> send_motion_;  ///< the refresh's gathered s then u, kept between steps
  PendingExchange refresh_;
  PendingExchange any_;  ///< start_any()'s reduction; any_in_, any_out_ its buffers
  int any_in_ = 0, any_out_ = 0;
};

}  // namespace phistar::decomposition
