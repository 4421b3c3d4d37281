// SPDX-License-Identifier: MIT
/// One pending event per particle in a complete binary tournament tree: leaf i holds particle i's
/// event time, each inner node the index of the earliest leaf below it. update() is O(log N) with
/// no allocation, the minimum is O(1), and since a particle has exactly one slot, rescheduling
/// overwrites instead of leaving stale entries behind (stale *content* — a partner that has
/// collided since — is caught lazily by collision counters). Ties resolve to the lower index, so
/// the event order is deterministic.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

namespace phistar::engine {

class EventTree {
 public:
  explicit EventTree(std::size_t n) : n_(n) {
    leaves_ = 1;
    while (leaves_ < n + 1) leaves_ <<= 1;  // one spare leaf for the sentinel index n (time +∞)
    time_.assign(n + 1, std::numeric_limits<double>::infinity());
    node_.assign(2 * leaves_, static_cast<std::uint32_t>(n));
    for (std::size_t i = 0; i < n; ++i) node_[leaves_ + i] = static_cast<std::uint32_t>(i);
    for (std::size_t k = leaves_ - 1; k >= 1; --k) node_[k] = pick(node_[2 * k], node_[2 * k + 1]);
  }

  void update(std::size_t i, double t) {
    time_[i] = t;
    for (std::size_t k = (leaves_ + i) >> 1; k >= 1; k >>= 1)
      node_[k] = pick(node_[2 * k], node_[2 * k + 1]);
  }
  std::size_t top() const { return node_[1]; }
  double top_time() const { return time_[node_[1]]; }
  double time(std::size_t i) const { return time_[i]; }
  /// Subtracts t0 from every time (re-basing the clock after a synchronisation); order is
  /// unchanged.
  void shift(double t0) {
    for (std::size_t i = 0; i < n_; ++i) time_[i] -= t0;
  }

 private:
  std::uint32_t pick(std::uint32_t a, std::uint32_t b) const { return time_[b] < time_[a] ? b : a; }
  std::size_t n_;
  std::size_t leaves_;
  std::vector<double> time_;
  std::vector<std::uint32_t> node_;
};

}  // namespace phistar::engine
