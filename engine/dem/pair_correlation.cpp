// SPDX-License-Identifier: MIT
#include "dem/pair_correlation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace phistar::engine::dem {

PairCorrelation pair_correlation(const DemParticles& p, const PeriodicCell& cell, int species,
                                 Domain& domain) {
  PairCorrelation out;
  out.species = species;
  std::vector<double> mine;  // reduced positions of this rank's grains of the species
  double diameter = 0.0;
  for (std::size_t i = 0; i < p.owned; ++i)
    if (p.species[i] == species) {
      mine.insert(mine.end(), p.s[i].begin(), p.s[i].end());
      diameter = std::max(diameter, 2.0 * p.radius[i]);
    }
  out.diameter = domain.max(diameter);
  const std::vector<double> all = domain.allgather(mine);
  const std::size_t n_all = all.size() / 3, n_mine = mine.size() / 3;
  const std::int64_t n_species = domain.sum(static_cast<std::int64_t>(n_mine));
  if (n_species < 2 || out.diameter <= 0.0) return out;
  const double D = out.diameter;
  const double r_max =
      std::min(2.5 * D, 0.5 * std::min({cell.length[0], cell.length[1], cell.length[2]}));
  const auto bins = static_cast<std::size_t>(std::floor(r_max / (out.bin * D)));
  out.counts.assign(bins, 0);
  for (std::size_t i = 0; i < n_mine; ++i) {
    const Vec3 si{mine[3 * i], mine[3 * i + 1], mine[3 * i + 2]};
    for (std::size_t j = 0; j < n_all; ++j) {
      const Vec3 l = cell.separation(si, Vec3{all[3 * j], all[3 * j + 1], all[3 * j + 2]});
      const double r = std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
      if (r <= 0.0) continue;  // itself
      const auto k = static_cast<std::size_t>(r / (out.bin * D));
      if (k < bins) ++out.counts[k];
    }
  }
  for (auto& c : out.counts) c = domain.sum(c);
  const double density = static_cast<double>(n_species) / cell.volume();
  for (std::size_t k = 0; k < bins; ++k) {
    const double a = k * out.bin * D, b = (k + 1) * out.bin * D;
    const double shell = 4.0 / 3.0 * std::numbers::pi * (b * b * b - a * a * a);
    out.r.push_back((k + 0.5) * out.bin);
    out.g.push_back(static_cast<double>(out.counts[k]) /
                    (static_cast<double>(n_species) * density * shell));
  }
  return out;
}

}  // namespace phistar::engine::dem
