// SPDX-License-Identifier: MIT
#include "dem/contact_forces.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "dem/grain_forces.hpp"

namespace phistar::engine::dem {

namespace {

// The pair arithmetic is plain scalar code, vectorised across pairs by `omp simd` loops: every lane
// rounds exactly like the scalar code (IEEE operations, no contraction), so the forces of the
// dynamics and the ones reported by pair_force() are the same bits. Branches are selects, so apart
// pairs are computed and discarded.
[[gnu::always_inline]] inline double select(bool m, double a, double b) { return m ? a : b; }

struct PairInput {
  double sa[3], sb[3], ua[3], ub[3];  // reduced positions and peculiar velocities of a and b
  double contact, root_mass, radius;  // PairConstants
};

/// Force f·n on b (n from a to b; −f·n on a), the magnitude f and the pair's 12 terms of the global
/// sums (stress, affine stiffness, affine viscosity: GrainSums), all +0 when the pair is apart.
struct PairResult {
  double fn[3], f, share[12];
  double touching;  // 1 or 0
};

template <ContactModel Model, bool Tensile>
[[gnu::always_inline]] inline void pair_kernel(const PairInput& in, const Vec3& L, const Vec3& rate,
                                               double E, double zeta, PairResult& out) {
  const double lx = PeriodicCell::image(in.sb[0] - in.sa[0]) * L[0];
  const double ly = PeriodicCell::image(in.sb[1] - in.sa[1]) * L[1];
  const double lz = PeriodicCell::image(in.sb[2] - in.sa[2]) * L[2];
  const double dist2 = lx * lx + ly * ly + lz * lz;
  const auto touching = dist2 < in.contact * in.contact;
  const double dist = std::sqrt(dist2);
  const double h = in.contact - dist;
  const double inv = 1.0 / dist;
  const double nx = lx * inv, ny = ly * inv, nz = lz * inv;
  double closing = 0.0;  // −(v_b − v_a)·n with v = u + ε̇ ∘ r
  closing -= (in.ub[0] - in.ua[0] + rate[0] * lx) * nx;
  closing -= (in.ub[1] - in.ua[1] + rate[1] * ly) * ny;
  closing -= (in.ub[2] - in.ua[2] + rate[2] * lz) * nz;
  double kn, cn;  // (Hertz: NaN for apart pairs, h < 0; discarded below)
  double f =
      ContactLaw::force_of<Model, Tensile>(E, zeta, h, closing, in.root_mass, in.radius, kn, cn);
  const double zero = 0.0;
  f = select(touching, f, zero);
  out.f = f;
  out.touching = select(touching, 1.0, zero);
  out.fn[0] = select(touching, f * nx, zero), out.fn[1] = select(touching, f * ny, zero);
  out.fn[2] = select(touching, f * nz, zero);
  const double fl = f * dist;
  out.share[0] = select(touching, fl * nx * nx, zero),
  out.share[1] = select(touching, fl * ny * ny, zero);
  out.share[2] = select(touching, fl * nz * nz, zero),
  out.share[3] = select(touching, fl * nx * ny, zero);
  out.share[4] = select(touching, fl * nx * nz, zero),
  out.share[5] = select(touching, fl * ny * nz, zero);
  const double ax = lx * lx * nx * nx, ay = ly * ly * ny * ny,
               az = lz * lz * nz * nz;  // (l_a n_a)²
  out.share[6] = select(touching, kn * ax, zero), out.share[7] = select(touching, kn * ay, zero);
  out.share[8] = select(touching, kn * az, zero);
  out.share[9] = select(touching, cn * ax, zero), out.share[10] = select(touching, cn * ay, zero);
  out.share[11] = select(touching, cn * az, zero);
}

/// The block sums of pair_rows<…, true>: Σ trunc(term · 2^e) per column — add_scaled's integers
/// over the 12 columns when every term is in range — and the count of pairs with a term out of
/// range (zero exactly when add_scaled's count of terms is zero; a count above zero makes the step
/// be recomputed coarser, the sums discarded).
struct BlockSums {
  std::int64_t v[12];
  std::int64_t over;  ///< pairs with a term out of range
};

/// Pair results of slots [q0, q1) (at most 128, so that the block sums cannot overflow their 64
/// bits), vectorised across pairs: fn into pair_force and, with Sums, the 12 terms of each pair
/// summed into `block` at the quanta 2⁻ᵉ of `scale`. Returns the number of touching pairs.
template <ContactModel Model, bool Tensile, bool Sums>
std::size_t pair_rows(const DemParticles& p, const PairSlots& slots, const Vec3& L,
                      const Vec3& rate, double E, double zeta, std::size_t q0, std::size_t q1,
                      PairForces& pair_force, const double* scale = nullptr,
                      BlockSums* block = nullptr) {
  const std::uint32_t* A3 = slots.a3.data();
  const std::uint32_t* B3 = slots.b3.data();
  const double* contact = slots.contact.data();
  const double* root_mass = slots.root_mass.data();
  const double* radius = slots.radius.data();
  const double* s = p.s.data()->data();
  const double* u = p.u.data()->data();
  double* out_x = pair_force.x.data();
  double* out_y = pair_force.y.data();
  double* out_z = pair_force.z.data();
  double touching = 0.0;  // (a sum of 0s and 1s: exact in any order)
  // Sums: each term times its group's 2ᵉ, truncated — add_scaled's integers for the terms in range.
  const double s0 = scale ? scale[0] : 0.0, s1 = scale ? scale[1] : 0.0,
               s2 = scale ? scale[2] : 0.0;
  constexpr double limit = kScaledLimit;
  std::int64_t b0 = 0, b1 = 0, b2 = 0, b3 = 0, b4 = 0, b5 = 0, b6 = 0, b7 = 0, b8 = 0, b9 = 0,
               b10 = 0, b11 = 0;
  std::int64_t over = 0;
  // 16 pairs per iteration where AVX-512 gives 32 vector registers: +8 % over the compiler's 8 (its
  // choice for the 32-bit slot indices), from more independent work per iteration; lanes round
  // alike, so the same bits.
#if defined(__AVX512F__)
#pragma omp simd simdlen(16) reduction(+ : touching, over, b0, b1, b2, b3, b4, b5, b6, b7, b8, b9, b10, b11)
#else
#pragma omp simd reduction(+ : touching, over, b0, b1, b2, b3, b4, b5, b6, b7, b8, b9, b10, b11)
#endif
  for (std::size_t q = q0; q < q1; ++q) {
    const std::uint32_t a = A3[q], b = B3[q];  // premultiplied: clean gathers (+4 % at N = 2916)
    const PairInput in{{s[a], s[a + 1], s[a + 2]},
                       {s[b], s[b + 1], s[b + 2]},
                       {u[a], u[a + 1], u[a + 2]},
                       {u[b], u[b + 1], u[b + 2]},
                       contact[q],
                       root_mass[q],
                       radius[q]};
    PairResult r;
    pair_kernel<Model, Tensile>(in, L, rate, E, zeta, r);
    touching += r.touching;
    out_x[q] = r.fn[0], out_y[q] = r.fn[1], out_z[q] = r.fn[2];
    if constexpr (Sums) {
      // add_scaled's steps, minus what cannot change the outcome: a term in range (|y| < 2⁵⁵, the
      // common case) is truncated as it is; one out of range (or NaN) only has to be noticed — the
      // step is then recomputed coarser and these sums discarded — so it adds 0 instead of its
      // clamp, and the count is of pairs with such a term (zero exactly when add_scaled's count of
      // terms is). Written out (a loop here would stop the vectoriser); no references to the sums
      // either, or the loop stays scalar.
      const double y0 = r.share[0] * s0, y1 = r.share[1] * s0, y2 = r.share[2] * s0,
                   y3 = r.share[3] * s0;
      const double y4 = r.share[4] * s0, y5 = r.share[5] * s0, y6 = r.share[6] * s1,
                   y7 = r.share[7] * s1;
      const double y8 = r.share[8] * s1, y9 = r.share[9] * s2, y10 = r.share[10] * s2,
                   y11 = r.share[11] * s2;
      const bool i0 = std::abs(y0) < limit, i1 = std::abs(y1) < limit, i2 = std::abs(y2) < limit;
      const bool i3 = std::abs(y3) < limit, i4 = std::abs(y4) < limit, i5 = std::abs(y5) < limit;
      const bool i6 = std::abs(y6) < limit, i7 = std::abs(y7) < limit, i8 = std::abs(y8) < limit;
      const bool i9 = std::abs(y9) < limit, i10 = std::abs(y10) < limit,
                 i11 = std::abs(y11) < limit;
      over += !(i0 & i1 & i2 & i3 & i4 & i5 & i6 & i7 & i8 & i9 & i10 & i11);
      const double zero = 0.0;
      b0 += static_cast<std::int64_t>(select(i0, y0, zero)),
          b1 += static_cast<std::int64_t>(select(i1, y1, zero));
      b2 += static_cast<std::int64_t>(select(i2, y2, zero)),
          b3 += static_cast<std::int64_t>(select(i3, y3, zero));
      b4 += static_cast<std::int64_t>(select(i4, y4, zero)),
          b5 += static_cast<std::int64_t>(select(i5, y5, zero));
      b6 += static_cast<std::int64_t>(select(i6, y6, zero)),
          b7 += static_cast<std::int64_t>(select(i7, y7, zero));
      b8 += static_cast<std::int64_t>(select(i8, y8, zero)),
          b9 += static_cast<std::int64_t>(select(i9, y9, zero));
      b10 += static_cast<std::int64_t>(select(i10, y10, zero));
      b11 += static_cast<std::int64_t>(select(i11, y11, zero));
    }
  }
  if constexpr (Sums) *block = {{b0, b1, b2, b3, b4, b5, b6, b7, b8, b9, b10, b11}, over};
  return static_cast<std::size_t>(touching);
}

/// Which pairs a call of forces() computes: the pairs of two owned grains (no ghost read), the
/// others and the per-grain sums, or both.
enum class Part { owned, rest, all };

/// Adds part `part` of the step's forces to `sums` (which the first part finds zeroed); the last
/// part writes p.force. `progress`, if set, is called now and then during the owned part.
template <ContactModel Model, bool Tensile>
void forces(DemParticles& p, const PeriodicCell& cell, const NeighbourList& list,
            const ContactLaw& law, const SumScales& scales, PairForces& pair_force, Part part,
            GrainSums& sums, const std::function<void()>& progress) {
  const Vec3 L = cell.length, rate = cell.strain_rate;
  const double E = law.stiffness(), zeta = law.damping_ratio();
  const PairSlots& slots = list.active();  // the apart pairs left out add ±0 (NeighbourList)
  const std::size_t n_pairs = slots.size();
  if (part != Part::rest) pair_force.resize(n_pairs);
  std::size_t touching = 0;
  // Pass 1: each pair once, in blocks whose results stay in cache. Pairs of owned a: their terms of
  // the global sums, each truncated to its group's quantum (exact_sum.hpp, as add_scaled) and added
  // as integers, so the totals do not depend on the order or on which rank holds the pair; apart
  // pairs add 0.
  constexpr std::size_t kBlock = 128;
  static constexpr int kColumn[12] = {0, 1, 2, 3,  4,  5,
                                      6, 7, 8, 15, 16, 17};  // shares → GrainSums slots
  const int exponent[12] = {scales.stress,    scales.stress,    scales.stress,    scales.stress,
                            scales.stress,    scales.stress,    scales.stiffness, scales.stiffness,
                            scales.stiffness, scales.viscosity, scales.viscosity, scales.viscosity};
  const std::size_t owned_pairs = slots.owned_a;
  const double scale[3] = {std::ldexp(1.0, scales.stress), std::ldexp(1.0, scales.stiffness),
                           std::ldexp(1.0, scales.viscosity)};
  // The slots [0, inner) pair two owned grains (PairSlots); a block boundary at `inner` changes no
  // integer sum.
  const std::size_t first = part == Part::rest ? slots.inner : 0;
  const std::size_t last = part == Part::owned ? slots.inner : owned_pairs;
  // A touching pair of two owned grains counts twice in `contacts` (once per owned member), one
  // with a ghost once.
  const std::size_t split = std::clamp(slots.inner, first, last);
  for (const auto& [begin, end, members] :
       {std::tuple{first, split, 2}, std::tuple{split, last, 1}})
    for (std::size_t q0 = begin; q0 < end; q0 += kBlock) {
      const std::size_t q1 = std::min(end, q0 + kBlock);
      BlockSums block;
      touching += members * pair_rows<Model, Tensile, true>(p, slots, L, rate, E, zeta, q0, q1,
                                                            pair_force, scale, &block);
      for (int c = 0; c < 12; ++c)
        sums.v[kColumn[c]] += static_cast<FixedPoint>(block.v[c]) * scaled_unit(exponent[c]);
      sums.overflow += static_cast<std::uint64_t>(
          block.over);  // a term out of range (or NaN): recomputed coarser
      // Every 512 pairs (a few µs) a decomposition may let its messages advance: MPI moves a large
      // message only inside MPI calls, so without them the ghosts' copies would wait for
      // finish_refresh().
      if (progress && (q0 / kBlock) % 4 == 3) progress();
    }
  if (part == Part::owned) {
    sums.contacts += touching;
    return;
  }
  // Kinetic stress Σ m u ⊗ u, each grain's term truncated to the kinetic group's quantum as the
  // pair terms are.
  const double kinetic_scale = std::ldexp(1.0, scales.kinetic);
  const FixedPoint kinetic_unit = scaled_unit(scales.kinetic);
  const double* m = p.mass.data();
  const double* u = p.u.data()->data();
  constexpr double limit = kScaledLimit;
  for (std::size_t i0 = 0; i0 < p.owned; i0 += kBlock) {
    const std::size_t i1 = std::min(p.owned, i0 + kBlock);
    std::int64_t k0 = 0, k1 = 0, k2 = 0, k3 = 0, k4 = 0, k5 = 0, over = 0;
#pragma omp simd reduction(+ : k0, k1, k2, k3, k4, k5, over)
    for (std::size_t i = i0; i < i1; ++i) {
      const double x = u[3 * i], y = u[3 * i + 1], z = u[3 * i + 2];
      const double y0 = m[i] * x * x * kinetic_scale, y1 = m[i] * y * y * kinetic_scale;
      const double y2 = m[i] * z * z * kinetic_scale, y3 = m[i] * x * y * kinetic_scale;
      const double y4 = m[i] * x * z * kinetic_scale, y5 = m[i] * y * z * kinetic_scale;
      const bool in0 = std::abs(y0) < limit, in1 = std::abs(y1) < limit, in2 = std::abs(y2) < limit;
      const bool in3 = std::abs(y3) < limit, in4 = std::abs(y4) < limit, in5 = std::abs(y5) < limit;
      over += !(in0 & in1 & in2 & in3 & in4 &
                in5);  // as in pair_rows: a grain with a term out of range
      const double zero = 0.0;
      k0 += static_cast<std::int64_t>(select(in0, y0, zero)),
          k1 += static_cast<std::int64_t>(select(in1, y1, zero));
      k2 += static_cast<std::int64_t>(select(in2, y2, zero)),
          k3 += static_cast<std::int64_t>(select(in3, y3, zero));
      k4 += static_cast<std::int64_t>(select(in4, y4, zero)),
          k5 += static_cast<std::int64_t>(select(in5, y5, zero));
    }
    const std::int64_t block[6] = {k0, k1, k2, k3, k4, k5};
    for (int c = 0; c < 6; ++c)
      sums.v[GrainSums::kKinetic + c] += static_cast<FixedPoint>(block[c]) * kinetic_unit;
    sums.overflow += static_cast<std::uint64_t>(over);
  }
  // Pairs with a ghost a: computed here for b's force only (a's owner counts the sums).
  touching += pair_rows<Model, Tensile, false>(p, slots, L, rate, E, zeta, owned_pairs, n_pairs,
                                               pair_force);
  sums.contacts += touching;
  // Pass 2: each owned grain's sum of its pairs, in partner-gid order (grain_forces.hpp).
  sum_grain_forces(slots, pair_force, p);
}

/// Calls forces<Model, Tensile>(…) for the law's model and viscous clipping.
void dispatch(DemParticles& p, const PeriodicCell& cell, const NeighbourList& list,
              const ContactLaw& law, const SumScales& scales, Part part, GrainSums& sums,
              const std::function<void()>& progress = {}) {
  // Per-pair scratch, kept between calls (one thread per rank; one step's parts at a time).
  static thread_local PairForces pair_force;
  if (law.model() == ContactModel::linear)
    law.tensile_viscous() ? forces<ContactModel::linear, true>(p, cell, list, law, scales,
                                                               pair_force, part, sums, progress)
                          : forces<ContactModel::linear, false>(p, cell, list, law, scales,
                                                                pair_force, part, sums, progress);
  else
    law.tensile_viscous() ? forces<ContactModel::hertz, true>(p, cell, list, law, scales,
                                                              pair_force, part, sums, progress)
                          : forces<ContactModel::hertz, false>(p, cell, list, law, scales,
                                                               pair_force, part, sums, progress);
}

template <ContactModel Model, bool Tensile>
double scalar_pair(const DemParticles& p, const PeriodicCell& cell, const ContactLaw& law,
                   std::uint32_t a, std::uint32_t b) {
  const PairConstants c = pair_constants(p, a, b);
  PairInput in;
  for (int k = 0; k < 3; ++k)
    in.sa[k] = p.s[a][k], in.sb[k] = p.s[b][k], in.ua[k] = p.u[a][k], in.ub[k] = p.u[b][k];
  in.contact = c.contact, in.root_mass = c.root_mass, in.radius = c.radius;
  PairResult out;
  pair_kernel<Model, Tensile>(in, cell.length, cell.strain_rate, law.stiffness(),
                              law.damping_ratio(), out);
  return out.f;
}
}  // namespace

double pair_force(const DemParticles& p, const PeriodicCell& cell, const ContactLaw& law,
                  std::uint32_t i, std::uint32_t j) {
  if (law.model() == ContactModel::linear)
    return law.tensile_viscous() ? scalar_pair<ContactModel::linear, true>(p, cell, law, i, j)
                                 : scalar_pair<ContactModel::linear, false>(p, cell, law, i, j);
  return law.tensile_viscous() ? scalar_pair<ContactModel::hertz, true>(p, cell, law, i, j)
                               : scalar_pair<ContactModel::hertz, false>(p, cell, law, i, j);
}

GrainSums compute_contact_forces(DemParticles& p, const PeriodicCell& cell,
                                 const NeighbourList& list, const ContactLaw& law,
                                 const SumScales& scales) {
  GrainSums sums;
  dispatch(p, cell, list, law, scales, Part::all, sums);
  return sums;
}

ContactForces::ContactForces(DemParticles& p, const PeriodicCell& cell, const NeighbourList& list,
                             const ContactLaw& law, const SumScales& scales)
    : p_(p), cell_(cell), list_(list), law_(law), scales_(scales) {}

void ContactForces::owned_pairs(const std::function<void()>& progress) {
  if (owned_done_) return;
  dispatch(p_, cell_, list_, law_, scales_, Part::owned, sums_, progress);
  owned_done_ = true;
}

GrainSums ContactForces::finish() {
  owned_pairs();
  dispatch(p_, cell_, list_, law_, scales_, Part::rest, sums_);
  return sums_;
}

namespace {
int exponent_for(const std::array<FixedPoint, GrainSums::kSize>& v, int at) {
  const double total = std::abs(from_fixed(v[at])) + std::abs(from_fixed(v[at + 1])) +
                       std::abs(from_fixed(v[at + 2]));
  if (!(total > 0.0)) return kScaledMaxExponent;
  return std::clamp(kScaledBits - 9 - std::ilogb(total), kScaledMinExponent, kScaledMaxExponent);
}
}  // namespace

SumScales SumScales::from(const GrainSums& previous) {
  return {exponent_for(previous.v, GrainSums::kStress),
          exponent_for(previous.v, GrainSums::kStiffness),
          exponent_for(previous.v, GrainSums::kViscosity),
          exponent_for(previous.v, GrainSums::kKinetic)};
}

bool SumScales::coarsen() {
  if (std::min({stress, stiffness, viscosity, kinetic}) <= kScaledMinExponent) return false;
  stress = std::max(kScaledMinExponent, stress - 16),
  stiffness = std::max(kScaledMinExponent, stiffness - 16);
  viscosity = std::max(kScaledMinExponent, viscosity - 16),
  kinetic = std::max(kScaledMinExponent, kinetic - 16);
  return true;
}

namespace {
Eigen::Matrix3d symmetric(const std::array<FixedPoint, GrainSums::kSize>& v, int at, double scale) {
  const double xx = from_fixed(v[at]), yy = from_fixed(v[at + 1]), zz = from_fixed(v[at + 2]);
  const double xy = from_fixed(v[at + 3]), xz = from_fixed(v[at + 4]), yz = from_fixed(v[at + 5]);
  Eigen::Matrix3d m;
  m << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  return m * scale;
}
}  // namespace

Eigen::Matrix3d GrainSums::stress(double volume) const {
  return symmetric(v, kStress, 1.0 / volume) + kinetic(volume);
}

Eigen::Matrix3d GrainSums::kinetic(double volume) const {
  return symmetric(v, kKinetic, 1.0 / volume);
}

Eigen::Vector3d GrainSums::stiffness(double volume) const {
  return Eigen::Vector3d(from_fixed(v[kStiffness]), from_fixed(v[kStiffness + 1]),
                         from_fixed(v[kStiffness + 2])) /
         volume;
}

Eigen::Vector3d GrainSums::viscosity(double volume) const {
  return Eigen::Vector3d(from_fixed(v[kViscosity]), from_fixed(v[kViscosity + 1]),
                         from_fixed(v[kViscosity + 2])) /
         volume;
}

}  // namespace phistar::engine::dem
