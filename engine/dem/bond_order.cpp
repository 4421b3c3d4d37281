// SPDX-License-Identifier: MIT
#include "dem/bond_order.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "dem/exact_sum.hpp"

namespace phistar::engine::dem {

namespace {
constexpr int kW = 14;  // Re, Im of q6m for m = 0 … 6

/// Y6m(n̂) for m = 0 … 6 (Condon–Shortley phase, orthonormal), as (Re, Im) pairs.
void y6(const Vec3& n, double* out) {
  const double theta = std::acos(std::clamp(n[2], -1.0, 1.0));
  const double phi = std::atan2(n[1], n[0]);
  for (int m = 0; m <= 6; ++m) {
    const double legendre = std::sph_legendre(6, m, theta);
    out[2 * m] = legendre * std::cos(m * phi);
    out[2 * m + 1] = legendre * std::sin(m * phi);
  }
}

/// Σ_{m=−6..6} a_m b_m* for vectors stored for m ≥ 0 (Y_{6,−m} = (−1)^m Y_{6m}*, so the m < 0 terms
/// mirror m > 0).
double dot(const double* a, const double* b) {
  double s = a[0] * b[0] + a[1] * b[1];
  for (int m = 1; m <= 6; ++m) s += 2.0 * (a[2 * m] * b[2 * m] + a[2 * m + 1] * b[2 * m + 1]);
  return s;
}
}  // namespace

BondOrder bond_order(const DemParticles& p, const PeriodicCell& cell, const NeighbourList& list,
                     Domain& domain) {
  if (list.skin() < BondOrder::kBondMargin)
    throw std::invalid_argument(
        "bond order: the neighbour skin must be at least 0.2 d (the bond margin)");
  BondOrder out;
  const std::size_t n = p.owned;
  std::vector<double> q(p.size() * kW, 0.0);  // normalised q̂6(i), ghosts filled by forward()
  std::vector<std::vector<std::uint32_t>> bonded(n);
  FixedPoint total[kW] = {};
  std::int64_t bonds = 0;
  double y[kW];
  for (std::size_t i = 0; i < n; ++i) {
    double local[kW] = {}, once[kW] = {};
    for (std::size_t k = list.begin(i); k < list.end(i); ++k) {
      const std::uint32_t j = list.partner(k);
      const Vec3 l = cell.separation(p.s[i], p.s[j]);
      const double dist = std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
      if (dist >= p.radius[i] + p.radius[j] + BondOrder::kBondMargin) continue;
      bonded[i].push_back(j);
      y6({l[0] / dist, l[1] / dist, l[2] / dist}, y);
      for (int c = 0; c < kW; ++c) local[c] += y[c];
      if (p.gid[i] < p.gid[j]) {
        for (int c = 0; c < kW; ++c) once[c] += y[c];
        ++bonds;
      }
    }
    for (int c = 0; c < kW; ++c) total[c] += to_fixed(once[c]);
    const double norm = std::sqrt(dot(local, local));
    if (norm > 0.0)
      for (int c = 0; c < kW; ++c) q[i * kW + c] = local[c] / norm;
  }
  domain.sum(total);
  out.bonds = domain.sum(bonds);
  if (out.bonds > 0) {
    double mean[kW];
    for (int c = 0; c < kW; ++c) mean[c] = from_fixed(total[c]) / static_cast<double>(out.bonds);
    out.q6 = std::sqrt(4.0 * std::numbers::pi / 13.0 * dot(mean, mean));
  }
  domain.forward(q, kW);
  std::int64_t crystal = 0;
  for (std::size_t i = 0; i < n; ++i) {
    int connections = 0;
    for (std::uint32_t j : bonded[i])
      connections += dot(&q[i * kW], &q[j * kW]) > BondOrder::kConnection;
    crystal += connections >= BondOrder::kConnections;
  }
  out.crystal_like = domain.sum(crystal);
  out.grains = domain.sum(static_cast<std::int64_t>(n));
  return out;
}

}  // namespace phistar::engine::dem
