// SPDX-License-Identifier: MIT
/// How the periodic cell is split among ranks, in reduced coordinates (fractions of the cell), so
/// that a shrinking or deforming cell never needs a new partition. Two kinds:
///  - RankGrid: a 3D grid of ranks with cuts per axis (uniform by default);
///  - BlockPartition: a grid of cell blocks each assigned to a rank, e.g. by METIS
///  (metis_partition.hpp) from
///    per-block work estimates — for uneven mixtures or clustered states.
/// Either answers: who owns a grain at s, and which other ranks must hold a ghost copy of it (every
/// rank whose region comes within h of s along every axis — a box test, a superset of the sphere of
/// radius h). No MPI here: the partition is plain data, identical on every rank.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hard_sphere_state.hpp"  // Vec3

namespace phistar::decomposition {

using engine::Vec3;

class Partition {
 public:
  virtual ~Partition() = default;
  virtual int ranks() const = 0;
  virtual int owner(const Vec3& s) const = 0;
  /// Appends to `out` (cleared first), once each and in increasing order, every rank other than
  /// `self` whose region comes within h[k] of s along each axis k (periodically).
  virtual void ghost_ranks(const Vec3& s, const Vec3& h, int self, std::vector<int>& out) const = 0;
  virtual std::string describe() const = 0;
};

class RankGrid final : public Partition {
 public:
  /// Uniform cuts: dims[k] equal slabs along axis k.
  explicit RankGrid(std::array<int, 3> dims);
  /// Cuts per axis: 0 = c_0 < c_1 < … < c_n = 1.
  explicit RankGrid(std::array<std::vector<double>, 3> cuts);
  /// The grid of `ranks` with the least cut area in a cell of these lengths; among equal areas the
  /// most even grid (smallest largest dimension: a cube on 4 ranks is cut 1×2×2, not 1×1×4), then
  /// the first found.
  static std::array<int, 3> dims_for(int ranks, const Vec3& lengths);

  int ranks() const override { return dims_[0] * dims_[1] * dims_[2]; }
  int owner(const Vec3& s) const override;
  void ghost_ranks(const Vec3& s, const Vec3& h, int self, std::vector<int>& out) const override;
  std::string describe() const override;
  const std::array<std::vector<double>, 3>& cuts() const { return cuts_; }

 private:
  int index(int k, double x) const;
  std::array<std::vector<double>, 3> cuts_;
  std::array<int, 3> dims_;
};

class BlockPartition final : public Partition {
 public:
  /// owner_of_block[(bx·nb_y + by)·nb_z + bz] for blocks of size 1/nb per axis.
  BlockPartition(std::array<int, 3> blocks, std::vector<int> owner_of_block, int ranks);

  int ranks() const override { return ranks_; }
  int owner(const Vec3& s) const override;
  void ghost_ranks(const Vec3& s, const Vec3& h, int self, std::vector<int>& out) const override;
  std::string describe() const override;
  const std::array<int, 3>& blocks() const { return blocks_; }
  const std::vector<int>& owners() const { return owner_; }

 private:
  int block(int k, double x) const;
  std::array<int, 3> blocks_;
  std::vector<int> owner_;
  int ranks_;
};

}  // namespace phistar::decomposition
