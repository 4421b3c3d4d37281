// SPDX-License-Identifier: MIT
/// Verlet neighbour lists of the DEM stage: every pair within r_i + r_j + skin, *full* (each pair listed from both
/// sides) and each grain's partners sorted by global id, so that per-grain force sums run in an order that no
/// decomposition can change. Built from one bin grid per species (bins ≥ that species' diameter + skin): a small
/// grain scans ±1 small-grain bins and ±1 large-grain bins, a large grain ±2–3 small-grain bins, so size ratio 3
/// never makes small grains test each other across large-grain-sized bins.
/// Besides the full lists, each pair within cutoff gets one *pair* slot so that its force is computed once
/// (half the work of full lists): pair (a, b) has gid_a < gid_b and at least one owned member; the pairs whose a
/// is owned come first, grouped by a and in gid_b order (a's share of the global sums), then the pairs whose a
/// is a ghost (computed here for b's force only; a's owner counts them). Every full-list entry points to its
/// pair and says which side it is.
/// Rebuilt when the largest displacement since the build (plus the cell's deformation acting on the longest
/// cutoff) could bring an unlisted pair into contact: 2·max|Δr| + max|ΔL/L|·(2 r_max + skin) > skin.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/dem_particles.hpp"

namespace phistar::engine::dem {

class NeighbourList {
 public:
  explicit NeighbourList(double skin) : skin_(skin) {}

  /// Lists, for each owned grain, every grain (owned or ghost) within cutoff. `max_radius` is the largest radius
  /// of the whole system (all ranks: the staleness test and the cell-size check must be the same everywhere);
  /// 0 takes the largest radius held here (one process).
  void build(const DemParticles& p, const PeriodicCell& cell, double max_radius = 0.0);
  /// True when motion or cell deformation since build() may have made the lists incomplete.
  bool stale(const DemParticles& p, const PeriodicCell& cell) const;

  std::size_t begin(std::size_t i) const { return offset_[i]; }
  std::size_t end(std::size_t i) const { return offset_[i + 1]; }
  std::uint32_t partner(std::size_t k) const { return partner_[k]; }
  /// Pair slot of full-list entry k, with kSideB set when the list's owner is the pair's b.
  std::uint32_t entry_pair(std::size_t k) const { return entry_pair_[k]; }
  static constexpr std::uint32_t kSideB = 1u << 31;
  /// Pair slots: [pair_begin(i), pair_begin(i + 1)) have a = owned grain i; [pair_begin(owned), pair_count())
  /// have a ghost a.
  std::size_t pair_begin(std::size_t i) const { return pair_offset_[i]; }
  std::size_t pair_count() const { return pair_a_.size(); }
  std::uint32_t pair_a(std::size_t q) const { return pair_a_[q]; }
  std::uint32_t pair_b(std::size_t q) const { return pair_b_[q]; }
  /// The slot arrays, for the vectorised force kernel. Besides a and b, each slot's constants, set at the build
  /// (read in slot order instead of gathering both grains' radii and masses and dividing): r_a + r_b,
  /// √m_eff (m_eff = m_a m_b/(m_a + m_b)), r_eff = r_a r_b/(r_a + r_b).
  const std::uint32_t* pair_a_data() const { return pair_a_.data(); }
  const std::uint32_t* pair_b_data() const { return pair_b_.data(); }
  const double* pair_contact_data() const { return pair_contact_.data(); }
  const double* pair_root_mass_data() const { return pair_root_mass_.data(); }
  const double* pair_radius_data() const { return pair_radius_.data(); }
  std::size_t pairs() const { return partner_.size(); }  ///< full-list entries
  std::uint64_t builds() const { return builds_; }
  double skin() const { return skin_; }

 private:
  void make_pairs(const DemParticles& p);
  double skin_;
  std::vector<std::size_t> offset_;
  std::vector<std::uint32_t> partner_;
  std::vector<std::uint32_t> entry_pair_, pair_a_, pair_b_;
  std::vector<std::size_t> pair_offset_;
  std::vector<double> pair_contact_, pair_root_mass_, pair_radius_;
  std::vector<Vec3> s_at_build_;
  Vec3 length_at_build_{0, 0, 0};
  double max_radius_ = 0.0;
  std::uint64_t builds_ = 0;
};

}  // namespace phistar::engine::dem
