// SPDX-License-Identifier: MIT
/// Verlet neighbour lists of the DEM stage: every pair within r_i + r_j + skin, *full* (each pair
/// listed from both sides) and each grain's partners sorted by global id, so that per-grain force
/// sums run in an order that no decomposition can change. Built from one bin grid per species (bins
/// ≥ that species' diameter + skin): a small grain scans ±1 small-grain bins and ±1 large-grain
/// bins, a large grain ±2–3 small-grain bins, so size ratio 3 never makes small grains test each
/// other across large-grain-sized bins. Besides the full lists, each pair within cutoff gets one
/// *pair* slot so that its force is computed once (half the work of full lists): pair (a, b) has
/// gid_a < gid_b and at least one owned member; the pairs whose a is owned come first, grouped by a
/// and in gid_b order (a's share of the global sums), then the pairs whose a is a ghost (computed
/// here for b's force only; a's owner counts them). Every full-list entry points to its pair and
/// says which side it is. Rebuilt when the largest displacement since the build (plus the cell's
/// deformation acting on the longest cutoff) could bring an unlisted pair into contact: 2·max|Δr| +
/// max|ΔL/L|·(2 r_max + skin) > skin. The force kernel runs over the *active* pairs only: the pairs
/// whose gap was below `active_skin` when they were last sorted (activate(), at every build and
/// whenever the same test with active_skin, counted from that sort and over owned and ghost grains
/// alike, fails: a local decision, no communication). The others are certainly apart, and an apart
/// pair adds exactly ±0 to a force and 0 to the fixed-point sums, so the forces are the same bits
/// as over the whole list while the kernel skips most of the skin's ~40 % of apart pairs. The
/// active slots are ordered pairs of two owned grains, owned a with a ghost b, ghost a: the first
/// group reads no ghost, so it can be computed while the ghosts are refreshed. The whole list
/// (skin) stays for the statistics, the bond order and the check's overlap scan.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "dem/dem_particles.hpp"

namespace phistar::engine::dem {

/// Pair slots for the force kernel (see NeighbourList). Slot q is the pair (a[q], b[q]), gid_a <
/// gid_b, with its constants set at the build (read in slot order instead of gathering both grains'
/// radii and masses and dividing): r_a + r_b, √m_eff (m_eff = m_a m_b/(m_a + m_b)), r_eff = r_a
/// r_b/(r_a + r_b). Slots [0, owned_a) have an owned a (in the whole list grouped by a; the active
/// slots put the pairs of two owned grains first), the rest a ghost a. Owned grain i's full-list
/// entries are [offset[i], offset[i + 1]) of `entry`, in partner-gid order, each a slot with kSideB
/// set when i is the pair's b.
struct PairSlots {
  static constexpr std::uint32_t kSideB = 1u << 31;
  std::vector<std::uint32_t> a, b;
  std::vector<std::uint32_t> a3,
      b3;  ///< 3a, 3b: offsets into the flat coordinate arrays (active slots only)
  std::vector<double> contact, root_mass, radius;
  std::size_t owned_a = 0;
  /// In the active slots, [0, inner) pair two owned grains (the pairs a decomposition can compute
  /// before the ghosts are refreshed), [inner, owned_a) an owned a with a ghost b; in the whole
  /// list inner = 0 (not sorted so).
  std::size_t inner = 0;
  std::vector<std::size_t> offset;
  std::vector<std::uint32_t> entry;
  /// The same entries laid out for the force kernel's per-grain sums (active pairs only): the owned
  /// grains in blocks of kBlockGrains, ordered by entry count within each window of kSortWindow
  /// storage positions (so that a block's lists are about as long, and the sums still sweep the
  /// pair forces in space order); block β holds grains block_grain[β·kBlockGrains + g] (kNoGrain
  /// pads the last block) and, for j < block_length[β], their j-th entries side by side in
  /// block_entry, the slot size() (a zero force) where a grain has fewer.
  static constexpr std::size_t kBlockGrains = 8;
  static constexpr std::size_t kSortWindow =
      1024;  // 512–2048 alike at N = 35 k; 128 slower (RESULTS.md)
  static constexpr std::uint32_t kNoGrain = ~0u;
  std::vector<std::uint32_t> block_grain, block_length, block_entry;
  std::size_t size() const { return a.size(); }
  /// Empties the slots (a, b, constants); `offset` and `entry` are rebuilt by their owner.
  void clear();
};

class NeighbourList {
 public:
  /// `active_skin` (≤ skin; negative: = skin) is the gap below which a pair is active (see above).
  explicit NeighbourList(double skin, double active_skin = -1.0)
      : skin_(skin), active_skin_(active_skin < 0.0 || active_skin > skin ? skin : active_skin) {}

  /// Lists, for each owned grain, every grain (owned or ghost) within cutoff. `max_radius` is the
  /// largest radius of the whole system (all ranks: the staleness test and the cell-size check must
  /// be the same everywhere); 0 takes the largest radius held here (one process).
  void build(const DemParticles& p, const PeriodicCell& cell, double max_radius = 0.0);
  /// True when motion or cell deformation since build() may have made the lists incomplete.
  bool stale(const DemParticles& p, const PeriodicCell& cell) const;
  /// Re-sorts the active pairs from the current positions (owned grains and ghosts) when motion or
  /// deformation since the last sort may have brought an inactive pair into contact; returns
  /// whether it did.
  bool refresh_active(const DemParticles& p, const PeriodicCell& cell);

  /// stale() and the owned grains' part of refresh_active()'s test in one pass over them (the
  /// per-step order: test, then — the owned grains unmoved — ghost refresh and refresh_active(p,
  /// cell, owned)). Maxima are exact in any order, so the decisions are those of the two separate
  /// calls.
  struct Excursions {
    bool stale = true;
    double owned_active2 =
        INFINITY;  ///< max |Δr|² of the owned grains since the last sort (∞: no sort to compare)
    double owned_build2 =
        INFINITY;  ///< max |Δr|² of the owned grains since the build (∞: not measured)
  };
  Excursions excursions(const DemParticles& p, const PeriodicCell& cell) const;

  /// Upper bounds of the two displacements excursions() measures (real units, current cell),
  /// carried from step to step so that most steps need no pass over the grains: advance_bounds()
  /// after each drift (`step` ≥ the largest displacement of an owned grain in it, `growth` ≥ the
  /// largest L_new/L_old), reset_bounds() after each measure; a build or an active sort sets its
  /// bound to 0. While bounded() returns a value, both tests certainly pass on the owned grains: it
  /// is excursions() with the exact maxima replaced by their bounds, so every decision taken from
  /// it (stale, refresh_active, resort_certain) is the one the exact values give.
  void advance_bounds(double step, double growth) {
    bound_build_ = bound_build_ * growth + step, bound_active_ = bound_active_ * growth + step;
  }
  void reset_bounds(const Excursions& measured) {
    bound_build_ = std::sqrt(measured.owned_build2),
    bound_active_ = std::sqrt(measured.owned_active2);
    ++measures_;
  }
  std::uint64_t measures() const {
    return measures_;
  }  ///< reset_bounds() calls: the steps that needed the pass
  std::optional<Excursions> bounded(const DemParticles& p, const PeriodicCell& cell) const;
  bool refresh_active(const DemParticles& p, const PeriodicCell& cell, const Excursions& owned);
  /// True when refresh_active(p, cell, owned) will re-sort whatever the ghosts did: its test
  /// already fails on the owned grains (a step then has no active pair to compute before the
  /// ghosts' refresh).
  bool resort_certain(const DemParticles& p, const PeriodicCell& cell,
                      const Excursions& owned) const;

  std::size_t begin(std::size_t i) const { return all_.offset[i]; }
  std::size_t end(std::size_t i) const { return all_.offset[i + 1]; }
  std::uint32_t partner(std::size_t k) const { return partner_[k]; }
  static constexpr std::uint32_t kSideB = PairSlots::kSideB;
  /// The active pairs (the force kernel's slots).
  const PairSlots& active() const { return active_; }
  std::size_t pairs() const { return partner_.size(); }  ///< full-list entries
  std::uint64_t builds() const { return builds_; }
  std::uint64_t activations() const {
    return activations_;
  }  ///< sorts of the active pairs, builds included
  double skin() const { return skin_; }
  double active_skin() const { return active_skin_; }

 private:
  void make_pairs(const DemParticles& p);
  void activate(const DemParticles& p, const PeriodicCell& cell);
  /// 2·max|Δr| + max|ΔL/L|·(2 r_max + skin) since (s0, L0) over the first n grains.
  double excursion(const DemParticles& p, const PeriodicCell& cell, const std::vector<Vec3>& s0,
                   const Vec3& L0, std::size_t n) const;
  /// max |Δr|² since s0 over grains [first, last), Δr the reduced displacement scaled by the
  /// current cell.
  double max_displacement2(const DemParticles& p, const PeriodicCell& cell,
                           const std::vector<Vec3>& s0, std::size_t first, std::size_t last) const;
  /// The test's value from a max |Δr|²: 2 max|Δr| + max|ΔL/L| (2 r_max + skin) since L0.
  double excursion_of(double max_disp2, const PeriodicCell& cell, const Vec3& L0) const;
  double skin_, active_skin_;
  std::vector<std::uint32_t> partner_;
  PairSlots all_, active_;
  std::vector<Vec3> s_at_build_, s_at_active_;
  Vec3 length_at_build_{0, 0, 0}, length_at_active_{0, 0, 0};
  double max_radius_ = 0.0;
  double bound_build_ = INFINITY, bound_active_ = INFINITY;  ///< see advance_bounds()
  std::uint64_t builds_ = 0, activations_ = 0, measures_ = 0;
  std::vector<std::uint32_t> active_slot_;  // scratch: all_ slot → active_ slot (or kNone)
};

}  // namespace phistar::engine::dem
