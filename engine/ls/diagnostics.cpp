// SPDX-License-Identifier: MIT
#include "ls/diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace phistar::engine {

namespace {
double min_image(double d, double box) { return d - box * std::nearbyint(d / box); }
}  // namespace

double min_gap(const HardSphereState& s) {
  const double dmax = *std::max_element(s.diameter.begin(), s.diameter.end());
  const double dmin = *std::min_element(s.diameter.begin(), s.diameter.end());
  const int n = std::max(1, static_cast<int>(std::floor(s.box / dmax)));
  std::vector<std::vector<std::size_t>> cells(static_cast<std::size_t>(n) * n * n);
  auto coord = [&](double x) { return std::min(n - 1, static_cast<int>(x / s.box * n)); };
  for (std::size_t i = 0; i < s.size(); ++i)
    cells[(coord(s.position[i][0]) * n + coord(s.position[i][1])) * n + coord(s.position[i][2])]
        .push_back(i);
  const int lo = n >= 3 ? -1 : 0, hi = n >= 3 ? 1 : n - 1;
  double gap = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const int c[3] = {coord(s.position[i][0]), coord(s.position[i][1]), coord(s.position[i][2])};
    for (int a = lo; a <= hi; ++a)
      for (int b = lo; b <= hi; ++b)
        for (int e = lo; e <= hi; ++e) {
          auto w = [&](int base, int off) { return n >= 3 ? (base + off + n) % n : off; };
          for (std::size_t j : cells[(w(c[0], a) * n + w(c[1], b)) * n + w(c[2], e)]) {
            if (j <= i) continue;
            double r2 = 0.0;
            for (int k = 0; k < 3; ++k) {
              const double d = min_image(s.position[j][k] - s.position[i][k], s.box);
              r2 += d * d;
            }
            gap = std::min(gap, (std::sqrt(r2) - 0.5 * (s.diameter[i] + s.diameter[j])) / dmin);
          }
        }
  }
  return gap;
}

std::vector<double> neighbour_distances(const HardSphereState& s, std::size_t i, double cutoff) {
  std::vector<double> out;
  for (std::size_t j = 0; j < s.size(); ++j) {
    if (j == i) continue;
    double r2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double d = min_image(s.position[j][k] - s.position[i][k], s.box);
      r2 += d * d;
    }
    if (r2 < cutoff * cutoff) out.push_back(std::sqrt(r2));
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace phistar::engine
