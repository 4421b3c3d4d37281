// SPDX-License-Identifier: MIT
#include "ls/placement.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

namespace phistar::engine {

double box_for_packing_fraction(const Composition& c, double phi) {
  return std::cbrt(c.solid_volume() / phi);
}

namespace {

/// Uniform grid of cells ≥ the largest diameter, holding indices of placed grains.
class PlacementGrid {
 public:
  PlacementGrid(double box, double cell_min) : box_(box) {
    n_ = std::max(1, static_cast<int>(std::floor(box / cell_min)));
    cells_.resize(static_cast<std::size_t>(n_) * n_ * n_);
  }
  int coord(double x) const { return std::min(n_ - 1, static_cast<int>(x / box_ * n_)); }
  std::size_t index(int a, int b, int c) const {
    auto w = [this](int k) { return (k % n_ + n_) % n_; };
    return (static_cast<std::size_t>(w(a)) * n_ + w(b)) * n_ + w(c);
  }
  void insert(const Vec3& p, std::size_t id) {
    cells_[index(coord(p[0]), coord(p[1]), coord(p[2]))].push_back(id);
  }

  /// True when a sphere of diameter d at p overlaps no placed sphere.
  bool free(const Vec3& p, double d, const HardSphereState& s) const {
    const int c0 = coord(p[0]), c1 = coord(p[1]), c2 = coord(p[2]);
    // With fewer than 3 cells per side, ±1 would visit cells twice: visit every cell once instead.
    const int lo = n_ >= 3 ? -1 : 0, hi = n_ >= 3 ? 1 : n_ - 1;
    for (int a = lo; a <= hi; ++a)
      for (int b = lo; b <= hi; ++b)
        for (int c = lo; c <= hi; ++c) {
          const auto& cell =
              n_ >= 3 ? cells_[index(c0 + a, c1 + b, c2 + c)] : cells_[index(a, b, c)];
          for (std::size_t j : cell) {
            double r2 = 0.0;
            for (int k = 0; k < 3; ++k) {
              double dx = s.position[j][k] - p[k];
              dx -= box_ * std::nearbyint(dx / box_);
              r2 += dx * dx;
            }
            const double sigma = 0.5 * (d + s.diameter[j]);
            if (r2 < sigma * sigma) return false;
          }
        }
    return true;
  }

 private:
  double box_;
  int n_;
  std::vector<std::vector<std::size_t>> cells_;
};

void fill_species_and_ids(HardSphereState& s, const std::vector<std::int32_t>& species,
                          const Composition& c) {
  s.species = species;
  s.diameter.resize(species.size());
  s.id.resize(species.size());
  for (std::size_t i = 0; i < species.size(); ++i) {
    s.diameter[i] = c.species[species[i]].diameter;
    s.id[i] = static_cast<std::int64_t>(i);
  }
  s.velocity.assign(species.size(), Vec3{0, 0, 0});
}

}  // namespace

HardSphereState place_random(
    const Composition& c, double phi, Rng& rng, std::int64_t max_failures,
    const std::function<void(std::size_t placed, std::uint64_t failed)>& progress,
    double progress_seconds) {
  using Clock = std::chrono::steady_clock;
  auto last = Clock::now();
  std::uint64_t failed = 0;
  HardSphereState s;
  s.box = box_for_packing_fraction(c, phi);
  if (s.box < 2.0 * c.max_diameter())
    throw PlacementError("the periodic box (L = " + std::to_string(s.box) +
                         ") is smaller than two of the largest grains");
  // Species order: largest first. Ids follow placement order within the file's species order
  // (species-major).
  std::vector<std::int32_t> species;
  for (std::size_t k = c.species.size(); k-- > 0;)
    species.insert(species.end(), static_cast<std::size_t>(c.species[k].count),
                   static_cast<std::int32_t>(k));
  fill_species_and_ids(s, species, c);
  s.position.resize(species.size());
  PlacementGrid grid(s.box, c.max_diameter());
  for (std::size_t i = 0; i < species.size(); ++i) {
    std::int64_t failures = 0;
    for (;;) {
      const Vec3 p{rng.uniform() * s.box, rng.uniform() * s.box, rng.uniform() * s.box};
      if (grid.free(p, s.diameter[i], s)) {
        s.position[i] = p;
        grid.insert(p, i);
        break;
      }
      if ((++failed & 0xFFFF) == 0 && progress &&
          std::chrono::duration<double>(Clock::now() - last).count() >= progress_seconds)
        progress(i, failed), last = Clock::now();
      if (++failures >= max_failures)
        throw PlacementError("random sequential addition jammed: placed " + std::to_string(i) +
                             " of " + std::to_string(species.size()) + " grains before " +
                             std::to_string(max_failures) +
                             " consecutive failed tries (RSA jams near 0.38 for one size; use a "
                             "lower phi or an FCC lattice)");
    }
  }
  return s;
}

HardSphereState place_fcc(const Composition& c, double phi) {
  if (c.species.size() != 1) throw PlacementError("an FCC lattice needs a single species");
  const std::int64_t n = c.total();
  const auto cells =
      static_cast<std::int64_t>(std::llround(std::cbrt(static_cast<double>(n) / 4.0)));
  if (4 * cells * cells * cells != n)
    throw PlacementError("an FCC lattice needs N = 4n³ grains (e.g. 1372, 2916, 4000); N = " +
                         std::to_string(n));
  const double phi_max = std::numbers::pi / (3.0 * std::numbers::sqrt2);
  if (phi > phi_max) throw PlacementError("an FCC lattice cannot exceed Φ = π/(3√2) ≈ 0.74048");
  HardSphereState s;
  s.box = box_for_packing_fraction(c, phi);
  fill_species_and_ids(s, std::vector<std::int32_t>(static_cast<std::size_t>(n), 0), c);
  const double a = s.box / static_cast<double>(cells);
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  std::size_t i = 0;
  for (std::int64_t x = 0; x < cells; ++x)
    for (std::int64_t y = 0; y < cells; ++y)
      for (std::int64_t z = 0; z < cells; ++z)
        for (const auto& b : basis) {
          // Offset by a/4 so no site sits exactly on the wrap boundary.
          s.position.push_back(
              {(x + b[0] + 0.25) * a, (y + b[1] + 0.25) * a, (z + b[2] + 0.25) * a});
          ++i;
        }
  return s;
}

void assign_velocities(HardSphereState& s, Rng& rng, MassLaw law) {
  const auto m = s.masses(law);
  Vec3 p{0, 0, 0};
  double mtot = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double sd = 1.0 / std::sqrt(m[i]);
    for (int k = 0; k < 3; ++k) {
      s.velocity[i][k] = sd * rng.normal();
      p[k] += m[i] * s.velocity[i][k];
    }
    mtot += m[i];
  }
  double twice_ke = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      s.velocity[i][k] -= p[k] / mtot;
      twice_ke += m[i] * s.velocity[i][k] * s.velocity[i][k];
    }
  const double f = std::sqrt(3.0 * static_cast<double>(s.size()) / twice_ke);
  for (auto& v : s.velocity)
    for (double& c : v) c *= f;
}

}  // namespace phistar::engine
