// SPDX-License-Identifier: MIT
/// What the DEM stage needs from a spatial decomposition, as an interface the engine owns (so the
/// engine stays free of MPI and decomposition/ depends on the engine, never the reverse). Every
/// call is collective: all ranks of the decomposition make the same calls in the same order.
///
/// Ghosts are plain copies of remote grains (same reduced position, velocity, radius, mass, gid,
/// species): the cell is periodic in reduced coordinates and relative vectors use the minimum
/// image, so a copy serves every periodic image and a grain is never its own ghost. This needs the
/// neighbour cutoff below half of each cell length (checked by the neighbour list). The
/// single-process SerialDomain therefore has no ghosts at all.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "dem/dem_particles.hpp"
#include "dem/exact_sum.hpp"
#include "dem/periodic_cell.hpp"

namespace phistar::engine::dem {

class Domain {
 public:
  virtual ~Domain() = default;

  /// Drops the ghosts, moves every owned grain to the rank that owns its position (this is also how
  /// the seeded state, all on the first rank, is scattered), then copies to each rank every remote
  /// grain i within radius_i + `reach` (real units, per axis) of its region, appended after the
  /// owned grains. With reach = r_max + skin every pair within r_i + r_j + skin has both grains on
  /// the ranks that own either, and a small grain travels less far than a large one (for a 1:3
  /// mixture its halo is 2.3 d instead of 3.3 d).
  virtual void redistribute(DemParticles& p, const PeriodicCell& cell, double reach) = 0;
  /// Copies the owners' current positions and velocities into the ghosts made by the last
  /// redistribute(), in two halves so that work that reads no ghost can run while the copies
  /// travel: start_refresh() reads the owned grains, finish_refresh() writes the ghosts. Between
  /// the two, the owned grains' s and u must not change and the ghosts' must not be read.
  virtual void start_refresh(DemParticles& p) = 0;
  virtual void finish_refresh(DemParticles& p) = 0;
  /// Lets a started refresh advance (between start_refresh and finish_refresh; may be a no-op).
  virtual void progress_refresh() {}
  void refresh_ghosts(DemParticles& p) { start_refresh(p), finish_refresh(p); }
  /// Copies one value per owned grain into the ghost slots (values.size() == p.size()).
  virtual void forward(std::vector<std::int32_t>& values) = 0;
  /// The same for `width` doubles per grain (values.size() == p.size() · width).
  virtual void forward(std::vector<double>& values, std::size_t width) = 0;

  /// Global reductions, identical on every rank.
  virtual void sum(std::span<FixedPoint> values) = 0;
  virtual std::int64_t sum(std::int64_t value) = 0;
  virtual double max(double value) = 0;
  virtual double min(double value) = 0;
  virtual bool any(bool value) = 0;
  /// any(value) in two halves, so that the step can go on while the answer travels: start_any() on
  /// every rank, then finish_any() returns the global answer. One at a time; between the two, no
  /// other collective call (start_refresh/finish_refresh are fine). By default the reduction runs,
  /// blocking, in finish_any().
  virtual void start_any(bool value) { started_any_ = value; }
  virtual bool finish_any() { return any(started_any_); }
  /// Concatenation of every rank's values, in rank order, on every rank.
  virtual std::vector<double> allgather(const std::vector<double>& mine) = 0;
  /// Copies the first rank's values to every rank.
  virtual void broadcast(std::span<double> values) = 0;

  virtual int rank() const = 0;
  virtual int ranks() const = 0;

 private:
  bool started_any_ = false;  ///< the default start_any's value
};

/// One process owning the whole cell: no ghosts, reductions are identities.
class SerialDomain final : public Domain {
 public:
  void redistribute(DemParticles& p, const PeriodicCell&, double) override {
    p.truncate_to_owned();
  }
  void start_refresh(DemParticles&) override {}
  void finish_refresh(DemParticles&) override {}
  void forward(std::vector<std::int32_t>&) override {}
  void forward(std::vector<double>&, std::size_t) override {}
  void sum(std::span<FixedPoint>) override {}
  std::int64_t sum(std::int64_t value) override { return value; }
  double max(double value) override { return value; }
  double min(double value) override { return value; }
  bool any(bool value) override { return value; }
  // (start_any/finish_any: the default, any() here being the identity)
  std::vector<double> allgather(const std::vector<double>& mine) override { return mine; }
  void broadcast(std::span<double>) override {}
  int rank() const override { return 0; }
  int ranks() const override { return 1; }
};

}  // namespace phistar::engine::dem
