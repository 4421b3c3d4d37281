// SPDX-License-Identifier: MIT
#include "composition.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace phistar::engine {

std::int64_t Composition::total() const {
  std::int64_t n = 0;
  for (const auto& s : species) n += s.count;
  return n;
}

double Composition::solid_volume() const {
  double v = 0.0;
  for (const auto& s : species)
    v += static_cast<double>(s.count) * std::numbers::pi / 6.0 * std::pow(s.diameter, 3);
  return v;
}

double Composition::volume_fraction(std::size_t k) const {
  const auto& s = species.at(k);
  return static_cast<double>(s.count) * std::numbers::pi / 6.0 * std::pow(s.diameter, 3) /
         solid_volume();
}

std::int64_t binary_large_count(std::int64_t n, double size_ratio, double large_fraction) {
  const double r3 = std::pow(size_ratio, 3);
  return std::llround(large_fraction * static_cast<double>(n) /
                      (large_fraction + (1.0 - large_fraction) * r3));
}

Composition binary_composition(std::int64_t n, double size_ratio, double large_fraction) {
  Composition c;
  const std::int64_t n2 =
      large_fraction > 0.0 ? binary_large_count(n, size_ratio, large_fraction) : 0;
  if (n - n2 < 1)
    throw std::invalid_argument("binary mixture leaves no small grain (N2 = " + std::to_string(n2) +
                                ")");
  c.species.push_back({1.0, n - n2});
  if (n2 > 0) c.species.push_back({size_ratio, n2});
  return c;
}

}  // namespace phistar::engine
