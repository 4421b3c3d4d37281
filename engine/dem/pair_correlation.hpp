// SPDX-License-Identifier: MIT
/// Radial distribution function of one species with itself, g_ss(r) — for mixtures the large–large
/// g22(r), a segregation indicator (docs/protocol.md §4): a first peak at r = D above a random
/// mixture's means large grains cluster. Ordered pairs (each pair twice) of species-s grains at
/// minimum-image distance r, normalised by the ideal-gas count N_s ρ_s ΔV_shell. Bins of 0.02 D up
/// to min(2.5 D, L_min / 2), D the species' diameter. Every rank gathers the species' positions
/// (N_s small: the large grains), counts its own grains' pairs, and the integer counts are summed:
/// the same g on any rank count. Collective; cost O(N_s² / ranks).
#pragma once

#include <vector>

#include "dem/dem_particles.hpp"
#include "dem/domain.hpp"
#include "dem/periodic_cell.hpp"

namespace phistar::engine::dem {

struct PairCorrelation {
  int species = 0;
  double diameter = 0.0;  ///< D of the species
  double bin = 0.02;      ///< bin width in D
  std::vector<double> r;  ///< bin centres, in D
  std::vector<double> g;
  std::vector<std::int64_t> counts;  ///< ordered pairs per bin
};

PairCorrelation pair_correlation(const DemParticles& p, const PeriodicCell& cell, int species,
                                 Domain& domain);

}  // namespace phistar::engine::dem
