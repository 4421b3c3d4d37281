// SPDX-License-Identifier: MIT
#include "dem/neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

namespace phistar::engine::dem {

void NeighbourList::build(const DemParticles& p, const PeriodicCell& cell, double max_radius) {
  const std::size_t n = p.size();
  // One bin grid per species, bins ≥ (species diameter + skin) in every direction.
  std::map<std::int32_t, double> species_radius;
  for (std::size_t i = 0; i < n; ++i)
    species_radius[p.species[i]] = std::max(species_radius[p.species[i]], p.radius[i]);
  struct Grid {
    double radius;
    int nb[3];
    std::vector<std::vector<std::uint32_t>> bins;
  };
  std::map<std::int32_t, Grid> grids;
  max_radius_ = 0.0;
  for (const auto& [sp, r] : species_radius) {
    Grid g;
    g.radius = r;
    for (int k = 0; k < 3; ++k)
      g.nb[k] = std::max(1, static_cast<int>(std::floor(cell.length[k] / (2.0 * r + skin_))));
    g.bins.resize(static_cast<std::size_t>(g.nb[0]) * g.nb[1] * g.nb[2]);
    grids.emplace(sp, std::move(g));
    max_radius_ = std::max(max_radius_, r);
  }
  max_radius_ = std::max(max_radius_, max_radius);
  // Ghosts are copies, not images (domain.hpp): every listed pair must have a unique minimum image.
  for (int k = 0; k < 3; ++k)
    if (2.0 * (2.0 * max_radius_ + skin_) >= cell.length[k])
      throw std::invalid_argument("neighbour list: cell length " + std::to_string(cell.length[k]) +
                                  " is below twice the longest cutoff " +
                                  std::to_string(2.0 * max_radius_ + skin_) + ": use more grains");
  auto bin_of = [](const Grid& g, const Vec3& s, int k) {
    return std::min(g.nb[k] - 1, static_cast<int>(s[k] * g.nb[k]));
  };
  for (std::size_t j = 0; j < n; ++j) {
    Grid& g = grids.at(p.species[j]);
    g.bins[(static_cast<std::size_t>(bin_of(g, p.s[j], 0)) * g.nb[1] + bin_of(g, p.s[j], 1)) *
               g.nb[2] +
           bin_of(g, p.s[j], 2)]
        .push_back(static_cast<std::uint32_t>(j));
  }
  all_.offset.assign(p.owned + 1, 0);
  partner_.clear();
  std::vector<std::uint32_t> found;
  for (std::size_t i = 0; i < p.owned; ++i) {
    found.clear();
    for (const auto& [sp, g] : grids) {
      int lo[3], hi[3], home[3];
      for (int k = 0; k < 3; ++k) {
        const double cutoff = p.radius[i] + g.radius + skin_;
        const int reach = static_cast<int>(std::ceil(cutoff / (cell.length[k] / g.nb[k])));
        home[k] = bin_of(g, p.s[i], k);
        if (2 * reach + 1 >= g.nb[k])
          lo[k] = -home[k], hi[k] = g.nb[k] - 1 - home[k];  // every bin once
        else
          lo[k] = -reach, hi[k] = reach;
      }
      for (int a = lo[0]; a <= hi[0]; ++a)
        for (int b = lo[1]; b <= hi[1]; ++b)
          for (int c = lo[2]; c <= hi[2]; ++c) {
            const int ba = (home[0] + a + g.nb[0]) % g.nb[0],
                      bb = (home[1] + b + g.nb[1]) % g.nb[1],
                      bc = (home[2] + c + g.nb[2]) % g.nb[2];
            for (std::uint32_t j :
                 g.bins[(static_cast<std::size_t>(ba) * g.nb[1] + bb) * g.nb[2] + bc]) {
              if (j == i) continue;
              const Vec3 r = cell.separation(p.s[i], p.s[j]);
              const double cut = p.radius[i] + p.radius[j] + skin_;
              if (r[0] * r[0] + r[1] * r[1] + r[2] * r[2] < cut * cut) found.push_back(j);
            }
          }
    }
    std::sort(found.begin(), found.end(),
              [&](std::uint32_t a, std::uint32_t b) { return p.gid[a] < p.gid[b]; });
    partner_.insert(partner_.end(), found.begin(), found.end());
    all_.offset[i + 1] = partner_.size();
  }
  make_pairs(p);
  activate(p, cell);
  s_at_build_.assign(p.s.begin(), p.s.begin() + static_cast<std::ptrdiff_t>(p.owned));
  length_at_build_ = cell.length;
  bound_build_ = 0.0;
  ++builds_;
}

void PairSlots::clear() {
  a.clear(), b.clear(), a3.clear(), b3.clear(), contact.clear(), root_mass.clear(), radius.clear();
  owned_a = 0, inner = 0;
}

void NeighbourList::make_pairs(const DemParticles& p) {
  const std::size_t owned = p.owned;
  PairSlots& s = all_;
  s.clear();
  s.entry.assign(partner_.size(), 0);
  std::vector<std::uint32_t> ghost_a, ghost_b;
  std::vector<std::size_t> ghost_entries;  // entries pointing to ghost-a pairs, fixed up below
  for (std::size_t i = 0; i < owned; ++i)
    for (std::size_t k = all_.offset[i]; k < all_.offset[i + 1]; ++k) {
      const std::uint32_t j = partner_[k];
      if (p.gid[j] > p.gid[i]) {
        s.entry[k] = static_cast<std::uint32_t>(s.a.size());
        s.a.push_back(static_cast<std::uint32_t>(i)), s.b.push_back(j);
      } else if (j >= owned) {  // a ghost with the lower gid: its pair lives here, for i's force
        s.entry[k] = static_cast<std::uint32_t>(ghost_a.size()) | kSideB;
        ghost_a.push_back(j), ghost_b.push_back(static_cast<std::uint32_t>(i));
        ghost_entries.push_back(k);
      }
    }
  s.owned_a = s.a.size();
  // Entries whose partner is an owned grain of lower gid: the pair was made from the partner's
  // list.
  for (std::size_t i = 0; i < owned; ++i)
    for (std::size_t k = all_.offset[i]; k < all_.offset[i + 1]; ++k) {
      const std::uint32_t j = partner_[k];
      if (j >= owned || p.gid[j] > p.gid[i]) continue;
      const auto first = partner_.begin() + static_cast<std::ptrdiff_t>(all_.offset[j]);
      const auto last = partner_.begin() + static_cast<std::ptrdiff_t>(all_.offset[j + 1]);
      const auto at = std::lower_bound(
          first, last, p.gid[i], [&](std::uint32_t x, std::int64_t g) { return p.gid[x] < g; });
      if (at == last || *at != i)  // lists are symmetric unless two grains share a gid
        throw std::logic_error("neighbour list: grain gid " + std::to_string(p.gid[i]) +
                               " is missing from the list of gid " + std::to_string(p.gid[j]) +
                               " (duplicate global ids?)");
      s.entry[k] = s.entry[static_cast<std::size_t>(at - partner_.begin())] | kSideB;
    }
  const auto base = static_cast<std::uint32_t>(s.a.size());
  for (std::size_t k : ghost_entries) s.entry[k] = ((s.entry[k] & ~kSideB) + base) | kSideB;
  s.a.insert(s.a.end(), ghost_a.begin(), ghost_a.end());
  s.b.insert(s.b.end(), ghost_b.begin(), ghost_b.end());
  if (s.a.size() >= kSideB)
    throw std::length_error("neighbour list: more than 2^31 pairs on one rank");
  if (3 * p.size() > 0xffffffffu)
    throw std::length_error("neighbour list: more than 2^32/3 grains on one rank");
  const std::size_t n = s.a.size();
  s.contact.resize(n), s.root_mass.resize(n), s.radius.resize(n);
  for (std::size_t q = 0; q < n; ++q) {
    const PairConstants c = pair_constants(p, s.a[q], s.b[q]);
    s.contact[q] = c.contact, s.root_mass[q] = c.root_mass, s.radius[q] = c.radius;
  }
}

namespace {
/// Builds s.block_grain, block_length and block_entry from s.offset and s.entry (see PairSlots).
void block_entries(PairSlots& s, std::size_t owned) {
  constexpr std::size_t G = PairSlots::kBlockGrains;
  std::vector<std::uint32_t>& order = s.block_grain;
  order.resize(owned);
  for (std::size_t i = 0; i < owned; ++i) order[i] = static_cast<std::uint32_t>(i);
  // By entry count within windows of storage order only: one global sort would sweep the pair
  // forces once per count, out of cache at large N; windows keep the sweep spatial (the grains are
  // stored along a Morton curve).
  const auto entries = [&](std::uint32_t x) { return s.offset[x + 1] - s.offset[x]; };
  for (std::size_t w = 0; w < owned; w += PairSlots::kSortWindow)
    std::stable_sort(order.begin() + w, order.begin() + std::min(owned, w + PairSlots::kSortWindow),
                     [&](std::uint32_t x, std::uint32_t y) { return entries(x) < entries(y); });
  order.resize((owned + G - 1) / G * G, PairSlots::kNoGrain);
  const auto zero = static_cast<std::uint32_t>(s.size());
  s.block_length.clear(), s.block_entry.clear();
  for (std::size_t g0 = 0; g0 < order.size(); g0 += G) {
    std::size_t longest = 0;
    for (std::size_t g = g0; g < g0 + G; ++g)
      if (order[g] != PairSlots::kNoGrain)
        longest = std::max(longest, s.offset[order[g] + 1] - s.offset[order[g]]);
    s.block_length.push_back(static_cast<std::uint32_t>(longest));
    for (std::size_t j = 0; j < longest; ++j)
      for (std::size_t g = g0; g < g0 + G; ++g) {
        const bool has =
            order[g] != PairSlots::kNoGrain && s.offset[order[g]] + j < s.offset[order[g] + 1];
        s.block_entry.push_back(has ? s.entry[s.offset[order[g]] + j] : zero);
      }
  }
}
}  // namespace

void NeighbourList::activate(const DemParticles& p, const PeriodicCell& cell) {
  constexpr std::uint32_t kNone = ~0u;
  const std::size_t n = all_.size();
  // Which slots are active: one vectorised pass (per slot cell.separation's operations and the
  // squared-distance test, in the same order, so the same answers), its flags held in active_slot_,
  // then branch-free compactions: the answer is random, and a branch on it mispredicted often.
  active_slot_.resize(n);
  {
    const double* sp = p.s.data()->data();
    const std::uint32_t *a = all_.a.data(), *b = all_.b.data();
    const double* contact = all_.contact.data();
    const double L0 = cell.length[0], L1 = cell.length[1], L2 = cell.length[2], skin = active_skin_;
    std::uint32_t* flag = active_slot_.data();
#pragma omp simd
    for (std::size_t q = 0; q < n; ++q) {
      const std::size_t i = 3 * std::size_t{a[q]}, j = 3 * std::size_t{b[q]};
      const double lx = PeriodicCell::image(sp[j] - sp[i]) * L0;
      const double ly = PeriodicCell::image(sp[j + 1] - sp[i + 1]) * L1;
      const double lz = PeriodicCell::image(sp[j + 2] - sp[i + 2]) * L2;
      const double cut = contact[q] + skin;
      flag[q] = lx * lx + ly * ly + lz * lz < cut * cut;
    }
  }
  // Pairs of two owned grains first (PairSlots::inner), then owned a with a ghost b, then ghost a.
  active_.clear();
  for (auto* v : {&active_.a, &active_.b, &active_.a3, &active_.b3}) v->resize(n);
  for (auto* v : {&active_.contact, &active_.root_mass, &active_.radius}) v->resize(n);
  std::size_t m = 0;
  const auto take = [&](std::size_t q, bool in) {
    active_.a[m] = all_.a[q], active_.b[m] = all_.b[q];
    active_.a3[m] = 3 * all_.a[q],
    active_.b3[m] = 3 * all_.b[q];  // < 2^32: make_pairs caps a rank's grains
    active_.contact[m] = all_.contact[q], active_.root_mass[m] = all_.root_mass[q],
    active_.radius[m] = all_.radius[q];
    active_slot_[q] = in ? static_cast<std::uint32_t>(m) : kNone;
    m += in;
  };
  const auto owned = static_cast<std::uint32_t>(p.owned);
  for (std::size_t q = 0; q < all_.owned_a; ++q)
    if (all_.b[q] < owned) take(q, active_slot_[q] != 0);
  active_.inner = m;
  for (std::size_t q = 0; q < all_.owned_a; ++q)
    if (all_.b[q] >= owned) take(q, active_slot_[q] != 0);
  active_.owned_a = m;
  for (std::size_t q = all_.owned_a; q < n; ++q) take(q, active_slot_[q] != 0);
  for (auto* v : {&active_.a, &active_.b, &active_.a3, &active_.b3}) v->resize(m);
  for (auto* v : {&active_.contact, &active_.root_mass, &active_.radius}) v->resize(m);
  // Each grain's active entries: its whole-list entries in the same (partner-gid) order, inactive
  // ones left out.
  active_.offset.assign(p.owned + 1, 0);
  active_.entry.resize(all_.entry.size());
  std::size_t k_out = 0;
  for (std::size_t i = 0; i < p.owned; ++i) {
    for (std::size_t k = all_.offset[i]; k < all_.offset[i + 1]; ++k) {
      const std::uint32_t e = all_.entry[k], q = active_slot_[e & ~kSideB];
      active_.entry[k_out] = q | (e & kSideB);
      k_out += q != kNone;
    }
    active_.offset[i + 1] = k_out;
  }
  active_.entry.resize(k_out);
  block_entries(active_, p.owned);
  s_at_active_.assign(p.s.begin(), p.s.end());
  length_at_active_ = cell.length;
  bound_active_ = 0.0;
  ++activations_;
}

bool NeighbourList::refresh_active(const DemParticles& p, const PeriodicCell& cell) {
  Excursions owned;
  if (s_at_active_.size() == p.size())
    owned.owned_active2 = max_displacement2(p, cell, s_at_active_, 0, p.owned);
  return refresh_active(p, cell, owned);
}

bool NeighbourList::refresh_active(const DemParticles& p, const PeriodicCell& cell,
                                   const Excursions& owned) {
  if (active_skin_ >= skin_) return false;  // every listed pair is active
  // The margin (1e−9 relative) covers the rounding of the distances and displacements, far below
  // it.
  if (s_at_active_.size() == p.size() && owned.owned_active2 < INFINITY) {
    const double d2 =
        std::max(owned.owned_active2, max_displacement2(p, cell, s_at_active_, p.owned, p.size()));
    if (excursion_of(d2, cell, length_at_active_) <= active_skin_ * (1.0 - 1e-9)) return false;
  }
  activate(p, cell);
  return true;
}

bool NeighbourList::resort_certain(const DemParticles& p, const PeriodicCell& cell,
                                   const Excursions& owned) const {
  if (active_skin_ >= skin_) return false;
  if (s_at_active_.size() != p.size() || !(owned.owned_active2 < INFINITY)) return true;
  return excursion_of(owned.owned_active2, cell, length_at_active_) > active_skin_ * (1.0 - 1e-9);
}

double NeighbourList::max_displacement2(const DemParticles& p, const PeriodicCell& cell,
                                        const std::vector<Vec3>& s0v, std::size_t first,
                                        std::size_t last) const {
  double max_disp2 = 0.0;
  // Displacement relative to the affine motion of the cell: the reduced displacement scaled by the
  // current cell. Flat arrays and written-out components, for the vectoriser (a maximum is exact in
  // any order).
  const double* s = p.s.data()->data();
  const double* s0 = s0v.data()->data();
  const double L0 = cell.length[0], L1 = cell.length[1], L2 = cell.length[2];
#pragma omp simd reduction(max : max_disp2)
  for (std::size_t i = first; i < last; ++i) {
    const double dx = PeriodicCell::image(s[3 * i] - s0[3 * i]) * L0;
    const double dy = PeriodicCell::image(s[3 * i + 1] - s0[3 * i + 1]) * L1;
    const double dz = PeriodicCell::image(s[3 * i + 2] - s0[3 * i + 2]) * L2;
    const double d2 = dx * dx + dy * dy + dz * dz;
    max_disp2 = max_disp2 > d2 ? max_disp2 : d2;
  }
  return max_disp2;
}

double NeighbourList::excursion_of(double max_disp2, const PeriodicCell& cell,
                                   const Vec3& L0v) const {
  double strain = 0.0;
  for (int k = 0; k < 3; ++k) strain = std::max(strain, std::abs(cell.length[k] / L0v[k] - 1.0));
  return 2.0 * std::sqrt(max_disp2) + strain * (2.0 * max_radius_ + skin_);
}

double NeighbourList::excursion(const DemParticles& p, const PeriodicCell& cell,
                                const std::vector<Vec3>& s0v, const Vec3& L0v,
                                std::size_t n) const {
  return excursion_of(max_displacement2(p, cell, s0v, 0, n), cell, L0v);
}

bool NeighbourList::stale(const DemParticles& p, const PeriodicCell& cell) const {
  if (s_at_build_.size() != p.owned) return true;
  return excursion(p, cell, s_at_build_, length_at_build_, p.owned) > skin_;
}

NeighbourList::Excursions NeighbourList::excursions(const DemParticles& p,
                                                    const PeriodicCell& cell) const {
  Excursions out;
  if (s_at_build_.size() != p.owned) return out;  // stale
  const bool with_active =
      s_at_active_.size() >= p.owned;  // (the sort's ghosts are checked by refresh_active)
  double build2 = 0.0, active2 = 0.0;
  const double* s = p.s.data()->data();
  const double* b0 = s_at_build_.data()->data();
  const double* a0 = with_active ? s_at_active_.data()->data() : b0;
  const double L0 = cell.length[0], L1 = cell.length[1], L2 = cell.length[2];
  // max_displacement2's arithmetic for both references in one pass over the owned grains.
#pragma omp simd reduction(max : build2, active2)
  for (std::size_t i = 0; i < p.owned; ++i) {
    const double bx = PeriodicCell::image(s[3 * i] - b0[3 * i]) * L0;
    const double by = PeriodicCell::image(s[3 * i + 1] - b0[3 * i + 1]) * L1;
    const double bz = PeriodicCell::image(s[3 * i + 2] - b0[3 * i + 2]) * L2;
    const double ax = PeriodicCell::image(s[3 * i] - a0[3 * i]) * L0;
    const double ay = PeriodicCell::image(s[3 * i + 1] - a0[3 * i + 1]) * L1;
    const double az = PeriodicCell::image(s[3 * i + 2] - a0[3 * i + 2]) * L2;
    const double b2 = bx * bx + by * by + bz * bz, d2 = ax * ax + ay * ay + az * az;
    build2 = build2 > b2 ? build2 : b2;
    active2 = active2 > d2 ? active2 : d2;
  }
  out.stale = excursion_of(build2, cell, length_at_build_) > skin_;
  out.owned_active2 = with_active ? active2 : INFINITY;
  out.owned_build2 = build2;
  return out;
}

std::optional<NeighbourList::Excursions> NeighbourList::bounded(const DemParticles& p,
                                                                const PeriodicCell& cell) const {
  if (s_at_build_.size() != p.owned || s_at_active_.size() < p.owned) return std::nullopt;
  if (!(bound_build_ < INFINITY) || !(bound_active_ < INFINITY)) return std::nullopt;
  // The bounds are inflated by 1e−6 and the thresholds shrunk by 1e−6 (far above the rounding of
  // the exact maxima), so a test passed here passes on the exact values.
  constexpr double kSlack = 1.0 + 1e-6;
  const double build = bound_build_ * kSlack, active = bound_active_ * kSlack;
  if (excursion_of(build * build, cell, length_at_build_) > skin_ / kSlack) return std::nullopt;
  if (active_skin_ < skin_ &&
      excursion_of(active * active, cell, length_at_active_) > active_skin_ * (1.0 - 1e-9) / kSlack)
    return std::nullopt;
  Excursions out;
  out.stale = false;
  out.owned_active2 = active * active;
  out.owned_build2 = build * build;
  return out;
}

}  // namespace phistar::engine::dem
