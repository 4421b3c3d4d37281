// SPDX-License-Identifier: MIT
/// Event-driven dynamics of elastic hard spheres, at fixed Φ or growing (Lubachevsky–Stillinger),
/// serial.
///
/// Algorithm. Every diameter is base_i · s(t) with s linear in t, so contact times solve a
/// quadratic (collision_time.hpp). Each sphere lives in a *neighbour shell* — a sphere of radius
/// R_i = r_i + δ around a fixed centre — and only pairs whose shells overlap can collide before one
/// of them leaves its shell (Donev, Torquato & Stillinger 2005). Shell exit is an event like a
/// collision; it rebuilds that particle's shell and its symmetric neighbour list from per-species
/// cell grids (cell ≥ one shell radius of that species), so a small grain never scans
/// large-grain-sized cells full of small grains: the 1:3 mixture costs about what one size costs.
/// Each particle holds one event (EventTree); an event whose partner has collided since is detected
/// by the partner's collision counter and simply re-predicted (lazy invalidation). Positions are
/// stored at each particle's own last event time.
///
/// Thermostat. Collisions of growing spheres add energy. When the kinetic temperature leaves 1 ±
/// tolerance the system is synchronised, velocities are rescaled to kT = T0 and every event is
/// re-predicted, so the growth rate γ = (d d_min/dt) / sqrt(kT/m_min) stays what the job asked for.
/// Between rescales the clock is re-based to 0 to keep event times small.
///
/// Invariants: no overlap beyond round-off at any event; elastic fixed-Φ runs conserve energy and
/// momentum.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <vector>

#include "hard_sphere_state.hpp"
#include "ls/event_tree.hpp"

namespace phistar::engine {

struct EdmdOptions {
  /// Shell thickness δ in units of the current smallest diameter: max(skin, dilute_skin / Φ). The
  /// second term (of the order of a mean free path, λ ≈ d / (6√2 Φ)) keeps dilute stages from
  /// spending an event per skin crossed.
  double skin = 0.2;
  double dilute_skin = 0.1;
  double temperature_tolerance =
      0.05;  ///< rescale velocities when |T/T0 − 1| exceeds this (growth only)
  /// A growth whose collision-virial Z (over the last N collisions) exceeds this has jammed: Φ1 is
  /// beyond the jamming density reachable at this rate, and grow_to throws JammedError instead of
  /// grinding forever.
  double max_reduced_pressure = 1e4;
  MassLaw masses = MassLaw::volume;
};

/// Thrown by grow_to when the packing jams before the target Φ (see
/// EdmdOptions::max_reduced_pressure).
class JammedError : public std::runtime_error {
 public:
  JammedError(double phi, double z, double target);
  double phi;
};

struct EdmdCounters {
  std::uint64_t collisions = 0;
  std::uint64_t shell_rebuilds = 0;
  std::uint64_t stale_events = 0;
  std::uint64_t rescales = 0;
  std::uint64_t grid_rebuilds = 0;
};

class EventDrivenMd {
 public:
  EventDrivenMd(const HardSphereState& s, EdmdOptions options);

  /// γ = (d d_min/dt) / sqrt(kT0/m_min); 0 for fixed-Φ elastic dynamics.
  void set_growth_rate(double gamma);

  /// `report` is called about every `seconds` of wall time while events run (a progress line);
  /// it cannot change the dynamics.
  void set_progress(std::function<void()> report, double seconds);

  /// Runs until n more collisions have happened.
  void run_collisions(std::uint64_t n);
  /// Grows until Φ equals phi (exactly, up to the rounding of one cube root); needs γ > 0 and phi >
  /// Φ now. Throws std::invalid_argument when the box is too small for the grains at phi.
  void grow_to(double phi);

  double packing_fraction() const;
  double kinetic_energy() const;  ///< Σ ½ m v², exact
  Vec3 momentum() const;
  /// Σ m |v| (the scale against which momentum conservation is judged).
  double momentum_scale() const;
  std::uint64_t collisions() const { return counters_.collisions; }
  /// Collisions per grain in the convention of LS codes: collisions / N (each grain takes part in
  /// twice as many).
  double collisions_per_particle() const;
  const EdmdCounters& counters() const { return counters_; }
  /// Mean length of the neighbour lists (a cost indicator for benchmarks).
  double mean_neighbours() const;

  /// Starts a new window for the collision-virial pressure.
  void reset_virial();
  /// Z = PV/(NkT) = 1 + Σ J·σ / (3 N ∫kT dt) over the window since reset_virial().
  double reduced_pressure() const;

  /// The configuration at the current time: positions wrapped into [0, L), current diameters.
  HardSphereState state() const;

 private:
  struct Grid {
    double cell = 0.0;
    int n = 1;
    double max_shell = 0.0;  ///< largest shell radius registered in this grid
    /// Shell centres stored contiguously per cell, so a neighbour search streams memory instead of
    /// chasing links.
    struct Entry {
      double x, y, z, shell;
      std::uint32_t id;
    };
    std::vector<std::vector<Entry>> cells;
  };

  double scale_at(double t) const { return s_ref_ + g_ * t; }
  double skin_now() const;
  void refresh_shells_if_skin_shrank();
  void advance(std::size_t i);
  void advance_clock(double t);
  void predict(std::size_t i);
  void predict_all();
  void collide(std::size_t i, std::size_t j);
  void rebuild_shell(std::size_t i);
  void build_all_shells();
  void rebuild_grid(std::size_t k);
  void grid_insert(std::size_t i);
  void grid_remove(std::size_t i);
  void link_neighbours_of(std::size_t i, bool only_higher);
  /// Brings every particle to now and re-bases the clock to 0; returns the old now.
  double synchronise();
  double rescale_temperature();
  /// Runs events up to t_stop or max_collisions; returns the block Z when a growth jams (> max),
  /// else 0.
  double run(double t_stop, std::uint64_t max_collisions);
  void check_box(double scale) const;

  void poll_progress();

  EdmdOptions options_;
  std::function<void()> progress_;
  double progress_seconds_ = 0.0;
  std::chrono::steady_clock::time_point progress_last_{};
  double box_, inv_box_, half_box_;
  std::size_t n_;
  /// Hot per-particle data in one cache line: position valid at the particle's own time t.
  struct alignas(64) Body {
    double x, y, z, t, vx, vy, vz, half_base;
  };
  std::vector<Body> p_;
  std::vector<double> base_, mass_, inv_mass_;
  std::vector<std::int32_t> species_;
  std::vector<std::int64_t> id_;
  // neighbour shells
  std::vector<double> cx_, cy_, cz_, shell_;
  std::vector<std::vector<std::uint32_t>> nbr_;
  std::vector<double> lane_;  ///< predict()'s per-neighbour scratch (t, B, C, A)
  std::vector<Grid> grids_;
  std::vector<std::int32_t> cell_,
      slot_;  ///< where each particle's entry sits in its species' grid
  // events
  EventTree tree_;
  std::vector<std::int32_t> partner_;
  std::vector<std::uint32_t> partner_count_, count_;
  // clock and growth
  double now_ = 0.0, s_ref_ = 1.0, skin_built_ = 0.0, g_ = 0.0, base_min_, base_max_, phi_unit_;
  double ke_, ke_target_;
  // collision virial window
  double virial_ = 0.0, kt_time_ = 0.0;
  // jam detector: the same sums over the current block of N collisions
  double block_virial_ = 0.0, block_kt_time_ = 0.0;
  std::uint64_t block_start_ = 0;
  EdmdCounters counters_;
};

}  // namespace phistar::engine
