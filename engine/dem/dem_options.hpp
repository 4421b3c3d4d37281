// SPDX-License-Identifier: MIT
/// The options of the DEM compaction stage (docs/protocol.md §3) and the two rules derived from
/// them that outputs need without a running system: the stress scale and the time step.
#pragma once

#include "dem/contact_law.hpp"
#include "dem/equilibrium_criteria.hpp"
#include "dem/periodic_cell.hpp"

namespace phistar::engine::dem {

struct DemOptions {
  ContactLaw law;  ///< at the job's stiffness level κ (the last stage of a continuation)
  /// The prescribed principal stresses σ11, σ22, σ33, in any unit: the smallest is the stress
  /// scale P (stress_scale()), the unit of every stress, force and tolerance of the stage, so that
  /// (7, 7, 7) and (1, 1, 1) give the same dimensionless state.
  Vec3 target_stress{1.0, 1.0, 1.0};
  /// dt / (small–small contact duration): 1/20, the coarse end of docs/protocol.md §3's 1/20–1/50.
  /// The final states are equilibria either way; over 20 D20 and 20 D10 samples Φ* moved by +1.8e−4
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
  EquilibriumTolerances tolerances;  ///< the criteria (docs/protocol.md §3)
  /// The net force that tolerances.force bounds (force_balance.hpp).
  ForceCriterion force_criterion = ForceCriterion::elastic;
  double phi_drift_window = 10.0;  ///< τ over which the Φ drift criterion is measured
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
  /// κ = 1e4 starts from 1e4 unless it sets 0 (default_continuation_start()).
  double continuation_start = 0.0;
  double continuation_factor = 10.0;
  /// τ over which κ rises geometrically from one stage to the next (dt following it). A jump by 10
  /// at once unloads the whole network (the stress jumps 10×, the cell overshoots, every grain lost
  /// its contacts in a D10 sample) and re-jams it elsewhere; a ramp lets the controller follow
  /// quasi-statically.
  double continuation_ramp = 5.0;
};

/// The stress scale P of prescribed principal stresses: the smallest (an isotropic state's
/// pressure, a triaxial state's confining pressure).
double stress_scale(const Vec3& prescribed);

/// The DEM time step at this law: `fraction` of the contact duration of two grains of the smallest
/// mass and radius (m_min = 1, r_min = 1/2 in the units of docs/protocol.md §3).
double time_step(const ContactLaw& law, double fraction, double m_min = 1.0, double r_min = 0.5);

}  // namespace phistar::engine::dem
