// SPDX-License-Identifier: MIT
#include "mpi_domain.hpp"

#include <cstring>
#include <stdexcept>

namespace phistar::decomposition {

using engine::dem::DemParticles;
using engine::dem::GrainRecord;
using engine::dem::PeriodicCell;

namespace {
template <typename T>
void put(std::vector<std::byte>& out, std::size_t at, const T& value) {
  std::memcpy(out.data() + at * sizeof(T), &value, sizeof(T));
}
template <typename T>
T get(const std::vector<std::byte>& in, std::size_t at) {
  T value;
  std::memcpy(&value, in.data() + at * sizeof(T), sizeof(T));
  return value;
}

std::vector<std::size_t> scaled(const std::vector<std::size_t>& offset, std::size_t bytes) {
  std::vector<std::size_t> out(offset);
  for (auto& o : out) o *= bytes;
  return out;
}

}  // namespace

MpiDomain::MpiDomain(Communicator comm, std::shared_ptr<const Partition> partition)
    : comm_(std::move(comm)), partition_(std::move(partition)) {
  if (partition_->ranks() != comm_.size())
    throw std::invalid_argument("MPI domain: " + partition_->describe() + " for " +
                                std::to_string(comm_.size()) + " ranks");
  send_offset_.assign(comm_.size() + 1, 0);
  recv_offset_.assign(comm_.size() + 1, 0);
  send_vec3_bytes_ = send_offset_, recv_vec3_bytes_ = recv_offset_;
}

void MpiDomain::redistribute(DemParticles& p, const PeriodicCell& cell, double reach) {
  const int ranks = comm_.size(), self = comm_.rank();
  p.truncate_to_owned();

  // Migration: every owned grain whose position another rank owns goes there.
  std::vector<int> owner(p.owned);
  std::vector<std::size_t> count(ranks + 1, 0);
  for (std::size_t i = 0; i < p.owned; ++i) {
    owner[i] = partition_->owner(p.s[i]);
    if (owner[i] != self) ++count[owner[i] + 1];
  }
  for (int r = 0; r < ranks; ++r) count[r + 1] += count[r];
  std::vector<std::byte> out(count.back() * sizeof(GrainRecord));
  {
    std::vector<std::size_t> at(count.begin(), count.end() - 1);
    for (std::size_t i = 0; i < p.owned; ++i)
      if (owner[i] != self) put(out, at[owner[i]]++, p.record(i));
  }
  std::vector<std::size_t> arrived_offset;
  const auto arrived = comm_.exchange(out, scaled(count, sizeof(GrainRecord)), arrived_offset);
  p.retain_owned([&](std::size_t i) { return owner[i] == self; });
  for (std::size_t k = 0; k < arrived.size() / sizeof(GrainRecord); ++k)
    p.append(get<GrainRecord>(arrived, k));
  p.owned = p.size();

  // Ghost plan: each owned grain to every rank whose region lies within its radius + reach.
  std::vector<std::vector<std::uint32_t>> to(ranks);
  std::vector<int> targets;
  for (std::size_t i = 0; i < p.owned; ++i) {
    const double halo = p.radius[i] + reach;
    const engine::Vec3 h{halo / cell.length[0], halo / cell.length[1], halo / cell.length[2]};
    partition_->ghost_ranks(p.s[i], h, self, targets);
    for (int r : targets) to[r].push_back(static_cast<std::uint32_t>(i));
  }
  send_index_.clear();
  send_offset_.assign(ranks + 1, 0);
  for (int r = 0; r < ranks; ++r) {
    send_index_.insert(send_index_.end(), to[r].begin(), to[r].end());
    send_offset_[r + 1] = send_index_.size();
  }
  out.assign(send_index_.size() * sizeof(GrainRecord), std::byte{0});
  for (std::size_t k = 0; k < send_index_.size(); ++k) put(out, k, p.record(send_index_[k]));
  std::vector<std::size_t> ghost_bytes;
  const auto ghosts = comm_.exchange(out, scaled(send_offset_, sizeof(GrainRecord)), ghost_bytes);
  recv_offset_ = ghost_bytes;
  for (auto& o : recv_offset_) o /= sizeof(GrainRecord);
  send_vec3_bytes_ = scaled(send_offset_, sizeof(engine::Vec3)),
  recv_vec3_bytes_ = scaled(recv_offset_, sizeof(engine::Vec3));
  first_ghost_ = p.owned;
  for (std::size_t k = 0; k < recv_offset_.back(); ++k) p.append(get<GrainRecord>(ghosts, k));
}

void MpiDomain::start_refresh(DemParticles& p) {
  if (comm_.size() == 1) return;
  // Positions and velocities travel as two messages per neighbour, received straight into the
  // ghosts' s and u (the ghosts of a rank are contiguous, in the order it sends them): no
  // unpacking. The send side gathers.
  const std::size_t n = send_index_.size();
  send_motion_.resize(2 * n);  // (same size each step: no allocation)
  for (std::size_t k = 0; k < n; ++k)
    send_motion_[k] = p.s[send_index_[k]], send_motion_[n + k] = p.u[send_index_[k]];
  const std::span<const engine::Vec3> out(send_motion_);
  const std::size_t ghosts = recv_offset_.back();
  comm_.start_exchange(std::as_bytes(out.first(n)), send_vec3_bytes_,
                       std::as_writable_bytes(std::span(p.s).subspan(first_ghost_, ghosts)),
                       recv_vec3_bytes_, refresh_);
  comm_.start_exchange(std::as_bytes(out.subspan(n)), send_vec3_bytes_,
                       std::as_writable_bytes(std::span(p.u).subspan(first_ghost_, ghosts)),
                       recv_vec3_bytes_, refresh_);
}

void MpiDomain::finish_refresh(DemParticles&) { refresh_.finish(); }

template <typename T>
void MpiDomain::forward_values(std::vector<T>& values, std::size_t width) {
  if (comm_.size() == 1) return;
  const std::size_t bytes = width * sizeof(T);
  std::vector<std::byte> out(send_index_.size() * bytes), in(recv_offset_.back() * bytes);
  for (std::size_t k = 0; k < send_index_.size(); ++k)
    std::memcpy(out.data() + k * bytes, values.data() + send_index_[k] * width, bytes);
  comm_.exchange(out, scaled(send_offset_, bytes), in, scaled(recv_offset_, bytes));
  for (std::size_t k = 0; k < recv_offset_.back(); ++k)
    std::memcpy(values.data() + (first_ghost_ + k) * width, in.data() + k * bytes, bytes);
}

void MpiDomain::forward(std::vector<std::int32_t>& values) { forward_values(values, 1); }
void MpiDomain::forward(std::vector<double>& values, std::size_t width) {
  forward_values(values, width);
}

}  // namespace phistar::decomposition
