// SPDX-License-Identifier: MIT
#include "partition.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace phistar::decomposition {

namespace {
/// Periodic distance from x to the interval [a, b) of [0, 1) (0 inside).
double distance_to(double x, double a, double b) {
  if (x >= a && x < b) return 0.0;
  const double before = a - x, after = x - b;  // one of them is positive
  auto wrap = [](double d) { return d - std::floor(d); };
  return std::min(wrap(before), wrap(after));
}

std::string join(const std::array<int, 3>& v) {
  return std::to_string(v[0]) + "×" + std::to_string(v[1]) + "×" + std::to_string(v[2]);
}
}  // namespace

RankGrid::RankGrid(std::array<int, 3> dims) {
  for (int k = 0; k < 3; ++k) {
    if (dims[k] < 1) throw std::invalid_argument("rank grid: dims must be ≥ 1");
    cuts_[k].resize(dims[k] + 1);
    for (int i = 0; i <= dims[k]; ++i) cuts_[k][i] = static_cast<double>(i) / dims[k];
    dims_[k] = dims[k];
  }
}

RankGrid::RankGrid(std::array<std::vector<double>, 3> cuts) : cuts_(std::move(cuts)) {
  for (int k = 0; k < 3; ++k) {
    const auto& c = cuts_[k];
    if (c.size() < 2 || c.front() != 0.0 || c.back() != 1.0 ||
        !std::is_sorted(c.begin(), c.end()) || std::adjacent_find(c.begin(), c.end()) != c.end())
      throw std::invalid_argument("rank grid: cuts must rise strictly from 0 to 1");
    dims_[k] = static_cast<int>(c.size()) - 1;
  }
}

std::array<int, 3> RankGrid::dims_for(int ranks, const Vec3& lengths) {
  std::array<int, 3> best{ranks, 1, 1};
  double best_area = std::numeric_limits<double>::infinity();
  for (int a = 1; a <= ranks; ++a) {
    if (ranks % a) continue;
    for (int b = 1; b <= ranks / a; ++b) {
      if ((ranks / a) % b) continue;
      const int c = ranks / a / b;
      // Cut planes along axis k: d_k − 1 (d_k if > 1, periodic: d_k planes), each of area V / L_k.
      auto planes = [](int d) { return d > 1 ? d : 0; };
      const double area = planes(a) / lengths[0] + planes(b) / lengths[1] + planes(c) / lengths[2];
      const bool tie = std::abs(area - best_area) <= 1e-12 * area;
      if ((area < best_area && !tie) ||
          (tie && std::max({a, b, c}) < std::max({best[0], best[1], best[2]})))
        best_area = area, best = {a, b, c};
    }
  }
  return best;
}

int RankGrid::index(int k, double x) const {
  const auto& c = cuts_[k];
  const auto it = std::upper_bound(c.begin() + 1, c.end() - 1, x);
  return static_cast<int>(it - c.begin()) - 1;
}

int RankGrid::owner(const Vec3& s) const {
  return (index(0, s[0]) * dims_[1] + index(1, s[1])) * dims_[2] + index(2, s[2]);
}

void RankGrid::ghost_ranks(const Vec3& s, const Vec3& h, int self, std::vector<int>& out) const {
  out.clear();
  std::array<std::vector<int>, 3> along;
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < dims_[k]; ++i)
      if (distance_to(s[k], cuts_[k][i], cuts_[k][i + 1]) <= h[k]) along[k].push_back(i);
  for (int a : along[0])
    for (int b : along[1])
      for (int c : along[2])
        if (const int r = (a * dims_[1] + b) * dims_[2] + c; r != self) out.push_back(r);
}

std::string RankGrid::describe() const { return "rank grid " + join(dims_); }

BlockPartition::BlockPartition(std::array<int, 3> blocks, std::vector<int> owner_of_block,
                               int ranks)
    : blocks_(blocks), owner_(std::move(owner_of_block)), ranks_(ranks) {
  if (owner_.size() != static_cast<std::size_t>(blocks[0]) * blocks[1] * blocks[2])
    throw std::invalid_argument("block partition: one owner per block");
  for (int o : owner_)
    if (o < 0 || o >= ranks) throw std::invalid_argument("block partition: owner out of range");
}

int BlockPartition::block(int k, double x) const {
  return std::min(blocks_[k] - 1, static_cast<int>(x * blocks_[k]));
}

int BlockPartition::owner(const Vec3& s) const {
  return owner_[(static_cast<std::size_t>(block(0, s[0])) * blocks_[1] + block(1, s[1])) *
                    blocks_[2] +
                block(2, s[2])];
}

void BlockPartition::ghost_ranks(const Vec3& s, const Vec3& h, int self,
                                 std::vector<int>& out) const {
  out.clear();
  std::array<std::vector<int>, 3> along;
  for (int k = 0; k < 3; ++k) {
    const int nb = blocks_[k];
    for (int i = 0; i < nb; ++i)
      if (distance_to(s[k], static_cast<double>(i) / nb, static_cast<double>(i + 1) / nb) <= h[k])
        along[k].push_back(i);
  }
  for (int a : along[0])
    for (int b : along[1])
      for (int c : along[2])
        if (const int r = owner_[(static_cast<std::size_t>(a) * blocks_[1] + b) * blocks_[2] + c];
            r != self)
          out.push_back(r);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

std::string BlockPartition::describe() const {
  return "METIS partition of " + join(blocks_) + " blocks";
}

}  // namespace phistar::decomposition
