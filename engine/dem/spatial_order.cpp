// SPDX-License-Identifier: MIT
#include "dem/spatial_order.hpp"

#include <algorithm>
#include <numeric>
#include <vector>

namespace phistar::engine::dem {

namespace {
/// The 10 low bits of v spread to every third bit.
std::uint32_t spread(std::uint32_t v) {
  v &= 0x3ffu;
  v = (v | (v << 16)) & 0x030000ffu;
  v = (v | (v << 8)) & 0x0300f00fu;
  v = (v | (v << 4)) & 0x030c30c3u;
  v = (v | (v << 2)) & 0x09249249u;
  return v;
}

/// Morton key of a reduced position in [0, 1)³ on a 2^10 grid per axis (30 bits: x, y, z
/// interleaved).
std::uint32_t morton_key(const Vec3& s) {
  std::uint32_t c[3];
  for (int k = 0; k < 3; ++k)
    c[k] = static_cast<std::uint32_t>(std::clamp(s[k], 0.0, 1.0) * 1023.999);
  return spread(c[0]) << 2 | spread(c[1]) << 1 | spread(c[2]);
}

template <typename T>
void permute(std::vector<T>& values, const std::vector<std::uint32_t>& order) {
  std::vector<T> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = values[order[k]];
  values.swap(out);
}
}  // namespace

void sort_spatially(DemParticles& p) {
  p.truncate_to_owned();
  const std::size_t n = p.owned;
  std::vector<std::uint32_t> key(n), order(n);
  for (std::size_t i = 0; i < n; ++i) key[i] = morton_key(p.s[i]);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return key[a] != key[b] ? key[a] < key[b] : p.gid[a] < p.gid[b];
  });
  permute(p.s, order), permute(p.u, order), permute(p.force, order), permute(p.radius, order);
  permute(p.mass, order), permute(p.gid, order), permute(p.species, order);
}

}  // namespace phistar::engine::dem
