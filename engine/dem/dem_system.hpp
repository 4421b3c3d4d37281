// SPDX-License-Identifier: MIT
/// Serial DEM compaction (PROTOCOL.md §3): frictionless soft spheres in a periodic orthorhombic
/// cell whose lengths are driven by the difference between the global stress (contacts + kinetic)
/// and the prescribed stresses, run until the equilibrium criteria hold. Units: d_min = 1, P = 1,
/// m_min = 1, τ = sqrt(m/(dP)).
///
/// Integration: velocity Verlet on peculiar velocities u (r = L∘s, ṙ = u + ε̇∘r, m u̇ = F − m ε̇∘u),
/// cell L̇ = ε̇∘L. Time step: a fraction of the small–small contact duration. Pressure controller:
/// ε̇_a = (σ_aa − P_a + Γ_a ε̇_a^old) / (C_a τ_c + Γ_a), capped at ±max_strain_rate, where C_a is the
/// network's affine stiffness along a (GrainSums::stiffness) and Γ_a its affine viscosity (the
/// dashpots' stress per unit strain rate, GrainSums::viscosity). Dividing by C makes the stress
/// error relax in about τ_c whatever the contact stiffness κ — no per-run tuning; the Γ terms take
/// the dashpots' instantaneous response to the rate out of the feedback (explicitly its gain is
/// −Γ/(C τ_c), above 1 for large-grain contacts at τ_c = 0.05, and the rate chattered between the
/// caps); the cap sets the compression speed while the grains are not yet jammed (C ≈ 0). Parallel:
/// the system runs on a Domain (domain.hpp). The seeded state is given on the first rank (the
/// others pass an empty one) and scattered by the domain; every step refreshes the ghosts, and
/// every global quantity is an exact reduction, so every rank takes the same decisions and the
/// trajectory of each grain is the same bits for any number of ranks. All public calls are
/// collective.
#pragma once

#include <Eigen/Dense>

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dem/contact_forces.hpp"
#include "dem/contact_law.hpp"
#include "dem/dem_particles.hpp"
#include "dem/domain.hpp"
#include "dem/neighbour_list.hpp"
#include "dem/statistics.hpp"
#include "hard_sphere_state.hpp"

namespace phistar::engine::dem {

struct DemOptions {
  ContactLaw law;                     ///< stiffness is κ (linear, k_n = κ P d) or Ẽ/P (Hertz)
  Vec3 target_stress{1.0, 1.0, 1.0};  ///< prescribed σ_aa in units of P
  /// dt / (small–small contact duration): 1/20, the coarse end of PROTOCOL.md §3's 1/20–1/50. The
  /// final states are equilibria either way; over 20 D20 and 20 D10 samples Φ* moved by +1.8e−4
  /// ± 2.8e−4 and −1.5e−5 ± 8.6e−5 against 1/50 (bench/RESULTS.md, 2026-12-13), for 2.5× fewer
  /// steps.
  double time_step_fraction = 0.05;
  double skin = 0.3;  ///< neighbour-list skin, in d
  /// Gap (in d) below which a listed pair is in the force kernel's active set (NeighbourList): the
  /// forces are the same bits for any value in (0, skin]; it only trades kernel work against
  /// re-sorts.
  double active_skin = 0.05;
  /// τ_c of the pressure controller, in τ. The affine stiffness overestimates a jammed disordered
  /// network's, so the real relaxation is slower than τ_c: with 1 τ a C01-like packing (N = 1372, κ
  /// = 1e4) still had a 1e−2 stress error after 180 τ; with 0.05 τ it met every criterion at 180 τ
  /// (FCC converges with either).
  double relaxation_time = 0.05;
  /// τ of the controller for the deviatoric part of the stress error (each axis's error minus their
  /// mean), in τ. 0 (the default): relaxation_time (the single-τ_c controller, bit for bit), except
  /// in the stiffer stages of a stiffness continuation, which get relaxation_time · κ0/κ (κ0 =
  /// continuation_start, κ the current level). The gain divides by the affine stiffness C ∝ κ,
  /// right for the volume but not for the cell's shape, which a nearly rigid network follows only
  /// by rearranging: at κ = 1e5 a direct run spends most of its τ with balanced forces and a
  /// deviatoric stress of ~1e−2 while Φ still creeps. Cutting that short in a direct run lowers Φ*
  /// (bench/RESULTS.md, 2026-12-14, eleventh session; κ = 1e5, τ_s = 0.005 τ: D10 −1e−5 ± 1.4e−4
  /// but D20 −1.5e−3 ± 5.5e−4; at κ = 1e4, D10 −5.3e−4), while after a κ0 = 1e4 equilibrium the
  /// stiff stage only has to follow the elastic change: D10 and D20 (16 samples each) at κ =
  /// 1e5 3.8× and 3.3× fewer steps than direct runs, Φ* +2.8e−4 ± 1.4e−4 and +3.4e−4 ± 3.7e−4 from
  /// them, each sample its κ = 1e4 Φ* − 2.5e−4 (D20 − 3.4e−4) to ±5e−5.
  double deviatoric_relaxation_time = 0.0;
  double max_strain_rate = 0.005;  ///< |ε̇| cap, in 1/τ
  /// The seed's velocities are thermal (kT = 1), which in DEM units would be a kinetic pressure ≈
  /// P: they are multiplied by this factor (0: start from rest, the quasi-static compression of the
  /// paper).
  double initial_velocity_scale = 0.0;
  // Equilibrium criteria (PROTOCOL.md §3)
  double force_tolerance = 1e-4;      ///< max |net force| on a non-rattler / (P ⟨d⟩²)
  double stress_tolerance = 1e-4;     ///< max |σ_aa / P_a − 1|
  double kinetic_tolerance = 1e-8;    ///< kinetic energy per grain / (P d³)
  double phi_drift_tolerance = 1e-5;  ///< |ΔΦ| over the last phi_drift_window
  double phi_drift_window = 10.0;     ///< in τ
  /// Settling: once |ΔΦ| over phi_drift_window falls below settle_drift, a drag of rate
  /// settle_damping (1/τ) acts on the fluctuating velocities until the end (0: plain damped
  /// dynamics throughout). Contact dashpots damp a mode of frequency ω at a rate ∝ ω², so the soft
  /// modes of a nearly rigid network ring for a long time after Φ has settled; a drag damps them
  /// all alike. The final state is an equilibrium by the same criteria. The switch must wait for Φ
  /// to stop creeping: at 1e−4 per 10 τ it fired during slow compactions and moved Φ* by up to 2e−3
  /// in 2 of 16 D20 samples; at 2e−5, 39 of 40 D20/D10 samples moved by ≤ 1.6e−4, one by −6.4e−4,
  /// the series means by ≤ 6e−5 (bench/RESULTS.md, 2026-12-13).
  double settle_damping = 0.5;
  double settle_drift = 2e-5;
  /// Stiffness continuation: the compaction starts at stiffness level κ = continuation_start (0: at
  /// the law's own) and, each time every criterion holds, multiplies κ by continuation_factor (the
  /// last stage at the law's κ), so the final state is an equilibrium at the law's stiffness. Each
  /// stage has its own time step (time_step_fraction of its contact duration) and a fresh Φ-drift
  /// window; the stiffer stages relax the cell's shape faster (deviatoric_relaxation_time).
  /// Measured (bench/RESULTS.md): 1e3 → 1e4 gives Φ* +5.3e−4 (a soft first stage packs denser); 1e4
  /// → 1e5 with the stiffer stages' shape control (2026-12-14) 3.3–5.4× fewer steps than a direct
  /// run and Φ* consistent with it, each sample its κ = 1e4 Φ* less the elastic change (without it,
  /// 2026-12-13: 1.4×, the stiff stage crept again). Off in the engine's defaults; a job file above
  /// κ = 1e4 starts from 1e4 unless it sets 0 (io/job.cpp).
  double continuation_start = 0.0;
  double continuation_factor = 10.0;
  /// τ over which κ rises geometrically from one stage to the next (dt following it). A jump by 10
  /// at once unloads the whole network (the stress jumps 10×, the cell overshoots, every grain lost
  /// its contacts in a D10 sample) and re-jams it elsewhere; a ramp lets the controller follow
  /// quasi-statically.
  double continuation_ramp = 5.0;
};

/// One stage of the stiffness continuation: its level κ and when it began.
struct StiffnessStage {
  double level = 0.0;
  double time = 0.0;
  std::uint64_t steps = 0;
};

/// One force-carrying contact, named by the grains' global ids (a < b).
struct ContactRecord {
  std::int64_t a, b;
  double force;
};

struct EquilibriumCheck {
  double max_force = 0.0;     ///< over non-rattlers, in P⟨d⟩²
  double stress_error = 0.0;  ///< max_a |σ_aa / P_a − 1|
  double kinetic_per_grain = 0.0;
  double phi_drift = 0.0;  ///< over the window (infinite until a full window has run)
  std::size_t rattlers = 0;
  std::size_t contacts = 0;  ///< force-carrying contacts between non-rattlers
  double max_overlap = 0.0;  ///< largest overlap h / (smaller radius of the pair)
  bool equilibrated = false;
};

/// Thrown by check() on every rank alike when an overlap reaches the smaller grain's radius (a
/// centre inside the other grain: the dynamics have blown up). `pairs` lists this rank's offending
/// pairs for the diagnostic.
class BlowUpError : public std::runtime_error {
 public:
  BlowUpError(const std::string& what, std::string pairs)
      : std::runtime_error(what), pairs_(std::move(pairs)) {}
  const std::string& pairs() const { return pairs_; }

 private:
  std::string pairs_;
};

/// What a DemSystem needs to continue bit for bit (checkpoint / restart): one rank's owned grains
/// with the forces of the last step (they were computed with mid-step velocities and the strain
/// rates of that step, so they cannot be recomputed), and the global state — cell, clock, the
/// controller's exact sums, the Φ history of the drift criterion. The grains of all ranks together
/// are each grain once; the global part is the same on every rank.
struct DemSnapshot {
  std::vector<GrainRecord> grains;
  PeriodicCell cell;
  double time = 0.0;
  std::uint64_t steps = 0;
  bool cell_fixed = false;
  std::vector<std::pair<double, double>> phi_history;
  std::array<FixedPoint, GrainSums::kSize> sums{};
  double settled_since = -1.0;  ///< time the settling drag switched on (−1: not yet)
  std::vector<StiffnessStage>
      stages;  ///< the continuation's stages so far (empty: one stage at the law's κ)
  /// The last check() before the save, which a run that stops before the next check reports (a time
  /// cap just after the save); none in a snapshot taken before any check or read from an older
  /// checkpoint.
  std::optional<EquilibriumCheck> last_check;
};

/// The DEM time step: options.time_step_fraction of the contact duration of two grains of the
/// smallest mass and radius (m_min = 1, r_min = 1/2 in the units of PROTOCOL.md §3).
double time_step(const DemOptions& options, double m_min = 1.0, double r_min = 0.5);

/// The controller's τ for the deviatoric part of the stress error at the law's current level: the
/// option, or when it is 0, relaxation_time · min(1, κ0/κ) in a stiffness continuation from κ0 and
/// relaxation_time otherwise.
double deviatoric_relaxation_time(const DemOptions& options);

class DemSystem {
 public:
  /// One process, no decomposition.
  DemSystem(const HardSphereState& seed, DemOptions options);
  /// On `domain` (kept by reference): `seed` is the whole state on the first rank, empty on the
  /// others.
  DemSystem(const HardSphereState& seed, DemOptions options, Domain& domain);
  /// The same in an orthorhombic cell of these lengths (seed positions in [0, L_a); seed.box
  /// unused).
  DemSystem(const HardSphereState& seed, DemOptions options, Domain& domain, const Vec3& lengths);
  /// Continues a saved system (`snapshot` holds any share of the grains on each rank, e.g. a block
  /// of a checkpoint file): the next step is bitwise the one the saved system would have taken, on
  /// any number of ranks.
  DemSystem(const DemSnapshot& snapshot, DemOptions options, Domain& domain);
  DemSystem(const DemSnapshot& snapshot, DemOptions options);  ///< the same on one process
  /// This rank's part of the state (owned grains, unless `with_grains` is false) and the global
  /// part. Not collective.
  DemSnapshot snapshot(bool with_grains = true) const;

  /// One velocity-Verlet step of grains and cell.
  void step();
  /// Evaluates the equilibrium criteria on the current state (finds rattlers: grains with < 4
  /// force-carrying contacts, removed iteratively). Part of the dynamics: it records Φ for the
  /// drift criterion and may switch on the settling drag or the next stiffness stage.
  EquilibriumCheck check();
  /// Checks are made at the first step at or after each multiple of kCheckInterval on the clock
  /// (and at step 0): a grid of absolute times, so that the trajectory does not depend on how a
  /// caller splits a run into run_until calls (progress intervals) or on where a restart resumes.
  static constexpr double kCheckInterval = 0.5;
  /// Steps until a check passes or max_steps; returns the last check (the state at the last grid
  /// time).
  EquilibriumCheck run_to_equilibrium(std::uint64_t max_steps);
  /// The same, stopping at time `until` (τ) instead: `until` need not be a grid time.
  EquilibriumCheck run_until(double until);

  /// Every touching pair whose lower-gid grain this rank owns, once, in (a, b) gid order, with its
  /// normal force (over all ranks: every touching pair exactly once). Collective: refreshes the
  /// ghosts' velocities first (a step ends with the owned grains' second half-kick, after the
  /// ghosts were copied).
  std::vector<ContactRecord> contacts();
  std::size_t grains() const { return grains_; }  ///< over all ranks
  /// Contact-network statistics and bond order of the current state (statistics.hpp,
  /// bond_order.hpp); `sensitivity`, if given, gets Σ_l f_kl / P per owned grain (in the owned
  /// order after the call). Collective: redistributes the grains and rebuilds the lists first
  /// (fresh ghosts and bond candidates).
  NetworkStatistics statistics(std::vector<double>* sensitivity = nullptr);
  double packing_fraction() const;
  Eigen::Matrix3d stress() const { return stress_; }
  double time() const { return time_; }
  /// When the settling drag switched on (DemOptions::settle_damping), −1 while it has not.
  double settled_since() const { return settled_since_; }
  /// The stiffness-continuation stages begun so far, the current one last
  /// (DemOptions::continuation_start); one stage at the law's κ when there is no continuation.
  const std::vector<StiffnessStage>& stiffness_stages() const { return stages_; }
  /// The contact law in force now (the current stage's stiffness).
  const ContactLaw& contact_law() const { return options_.law; }
  double time_step() const { return dt_; }
  std::uint64_t steps() const { return steps_; }
  const PeriodicCell& cell() const { return cell_; }
  const DemParticles& particles() const { return p_; }
  const NeighbourList& neighbours() const { return list_; }
  Domain& domain() { return *domain_; }
  /// Calls `observer` (collectively: every rank at the same step) after each step of run_until /
  /// run_to_equilibrium whose count is a multiple of `every` (0: never) — for trajectory frames; it
  /// must not change the system.
  void set_step_observer(std::uint64_t every, std::function<void()> observer) {
    observe_every_ = every, observer_ = std::move(observer);
  }
  /// Holds the cell still (strain rates 0) from the next step on, or hands it back to the
  /// controller.
  void fix_cell(bool fixed) { cell_fixed_ = fixed; }
  /// Sets the cell's strain rates (a saved state's, for its viscous forces); the next step
  /// recomputes them.
  void set_strain_rate(const Vec3& rate) { cell_.strain_rate = rate; }

 private:
  /// Forces and reduced sums of this step; `started`: a ContactForces of this step whose first part
  /// is done.
  void compute_forces(ContactForces* started = nullptr);
  void update_strain_rates();
  void redistribute();
  void start(const HardSphereState& seed, const Vec3* lengths);
  /// The set-up shared by every constructor once p_ and cell_ hold the owned grains: global sizes,
  /// time step, halo, first distribution.
  void set_up();
  void restore(const DemSnapshot& snapshot);
  /// Begins stage `level` of the continuation: κ ramps up to it from the next step on.
  void set_stage(double level);
  /// κ at time t: the current stage's, or on the ramp to it.
  double level_at(double t) const;
  bool ramping(double t) const {
    return stages_.size() > 1 && t < stages_.back().time + options_.continuation_ramp;
  }
  /// The law's stiffness and the time step at level κ.
  void apply_level(double level);

  std::unique_ptr<Domain> own_domain_;  ///< the SerialDomain of the one-process constructor
  Domain* domain_;
  DemOptions options_;
  PeriodicCell cell_;
  DemParticles p_;
  NeighbourList list_;
  GrainSums sums_;
  Eigen::Matrix3d stress_ = Eigen::Matrix3d::Zero();
  double dt_ = 0.0, time_ = 0.0, solid_volume_ = 0.0, mean_diameter_ = 0.0, halo_ = 0.0,
         max_radius_ = 0.0;
  double reach_ =
      0.0;  ///< a grain is a ghost wherever it is within its radius + reach_ of a rank (Domain)
  std::size_t grains_ = 0;
  bool cell_fixed_ = false;
  double settled_since_ = -1.0;  ///< DemOptions::settle_damping: when it switched on (−1: not yet)
  EquilibriumCheck last_check_;  ///< the last check() (none yet: not equilibrated)
  bool has_check_ =
      false;  ///< whether last_check_ holds a check (of this object, or of the saved system)
  /// The runs' common loop: steps to each grid time and checks there, until `go_on` says stop or a
  /// check passes.
  template <typename GoOn>
  EquilibriumCheck run_while(GoOn go_on);
  double final_level_ = 0.0;          ///< the law's κ: the last stage of the continuation
  double m_min_ = 1.0, r_min_ = 0.5;  ///< of the smallest grains: the time step's contact duration
  std::vector<StiffnessStage> stages_;
  std::uint64_t steps_ = 0;
  std::deque<std::pair<double, double>> phi_history_;  ///< (time, Φ) at each check
  std::uint64_t observe_every_ = 0;
  std::function<void()> observer_;
  void observed_step() {
    step();
    if (observe_every_ && steps_ % observe_every_ == 0) observer_();
  }
};

}  // namespace phistar::engine::dem
