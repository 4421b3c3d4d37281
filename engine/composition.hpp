// SPDX-License-Identifier: MIT
/// Species of a sphere assembly: diameter and count per species, sorted by diameter so that species
/// 0 is the smallest (the length unit d of docs/protocol.md §3). Masses follow the same material
/// density: m ∝ d³, with the smallest grain of mass 1. The binary helper turns (N, p, D/d) into
/// (N1, N2) by rounding N2 = pN / (p + (1 − p)(D/d)³) to the nearest integer, which reproduces
/// every N2 of the paper's Table 1.
#pragma once

#include <cstdint>
#include <vector>

namespace phistar::engine {

struct Species {
  double diameter = 1.0;  ///< in units of the smallest species' diameter
  std::int64_t count = 0;
};

struct Composition {
  std::vector<Species> species;  ///< ascending diameter; species[0].diameter == 1

  std::int64_t total() const;
  double max_diameter() const { return species.back().diameter; }
  /// Σ N_k π d_k³ / 6 in units of d³.
  double solid_volume() const;
  /// Volume fraction of species k among the solid, e.g. p for the large grains of a binary mixture.
  double volume_fraction(std::size_t k) const;
  static double mass(double diameter) { return diameter * diameter * diameter; }
};

/// Binary mixture of N grains with size ratio D/d and large-grain solid volume fraction p (0 ≤ p <
/// 1). p = 0 gives one species. Throws std::invalid_argument when the rounding leaves no small
/// grain.
Composition binary_composition(std::int64_t n, double size_ratio, double large_fraction);

/// Number of large grains of the binary helper (see file note).
std::int64_t binary_large_count(std::int64_t n, double size_ratio, double large_fraction);

}  // namespace phistar::engine
