// SPDX-License-Identifier: MIT
#include "metis_partition.hpp"

#include <metis.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace phistar::decomposition {

std::array<int, 3> block_grid(const Vec3& lengths, double min_side) {
  std::array<int, 3> b;
  for (int k = 0; k < 3; ++k)
    b[k] = std::clamp(static_cast<int>(std::floor(lengths[k] / min_side)), 1, 32);
  return b;
}

std::vector<std::int64_t> block_work(const engine::HardSphereState& state,
                                     const std::array<int, 3>& blocks, double d_min) {
  std::vector<std::int64_t> work(static_cast<std::size_t>(blocks[0]) * blocks[1] * blocks[2], 0);
  if (state.size() == 0) return work;
  if (d_min <= 0.0) d_min = *std::min_element(state.diameter.begin(), state.diameter.end());
  for (std::size_t i = 0; i < state.size(); ++i) {
    std::size_t b = 0;
    for (int k = 0; k < 3; ++k) {
      double s = state.position[i][k] / state.box;
      s -= std::floor(s);
      b = b * blocks[k] +
          static_cast<std::size_t>(std::min(blocks[k] - 1, static_cast<int>(s * blocks[k])));
    }
    const double r = state.diameter[i] / d_min;
    work[b] += 1 + std::llround(r * r);
  }
  return work;
}

BlockPartition metis_partition(const std::array<int, 3>& blocks,
                               const std::vector<std::int64_t>& work, int ranks) {
  const idx_t n = blocks[0] * blocks[1] * blocks[2];
  if (ranks == 1) return BlockPartition(blocks, std::vector<int>(n, 0), 1);
  if (n < ranks)
    throw std::invalid_argument("METIS partition: " + std::to_string(n) + " blocks for " +
                                std::to_string(ranks) + " ranks; use the rank grid or more grains");
  std::vector<idx_t> xadj{0}, adjncy, vwgt(work.begin(), work.end());
  for (auto& w : vwgt) w = std::max<idx_t>(w, 1);  // METIS dislikes zero-weight vertices
  for (int a = 0; a < blocks[0]; ++a)
    for (int b = 0; b < blocks[1]; ++b)
      for (int c = 0; c < blocks[2]; ++c) {
        const idx_t self = (a * blocks[1] + b) * blocks[2] + c;
        std::vector<idx_t> adj;
        for (int da = -1; da <= 1; ++da)
          for (int db = -1; db <= 1; ++db)
            for (int dc = -1; dc <= 1; ++dc) {
              const int x = (a + da + blocks[0]) % blocks[0], y = (b + db + blocks[1]) % blocks[1],
                        z = (c + dc + blocks[2]) % blocks[2];
              const idx_t other = (x * blocks[1] + y) * blocks[2] + z;
              if (other != self) adj.push_back(other);
            }
        std::sort(adj.begin(),
                  adj.end());  // small grids wrap onto the same neighbour: one link each
        adj.erase(std::unique(adj.begin(), adj.end()), adj.end());
        adjncy.insert(adjncy.end(), adj.begin(), adj.end());
        xadj.push_back(static_cast<idx_t>(adjncy.size()));
      }
  idx_t ncon = 1, nparts = ranks, objval = 0;
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_SEED] = 20260101;
  options[METIS_OPTION_UFACTOR] = 30;  // 3 % imbalance
  std::vector<idx_t> part(n);
  idx_t nv = n;
  const int status =
      METIS_PartGraphKway(&nv, &ncon, xadj.data(), adjncy.data(), vwgt.data(), nullptr, nullptr,
                          &nparts, nullptr, nullptr, options, &objval, part.data());
  if (status != METIS_OK)
    throw std::runtime_error("METIS_PartGraphKway failed (status " + std::to_string(status) + ")");
  return BlockPartition(blocks, std::vector<int>(part.begin(), part.end()), ranks);
}

}  // namespace phistar::decomposition
