// SPDX-License-Identifier: MIT
#include "dem/contact_forces.hpp"

#include <algorithm>
#include <cmath>

namespace phistar::engine::dem {

namespace {
/// Force of pair q (a, b) as f·n with n from a to b (0 and false when apart), its magnitude in `f_out` if
/// given, and a's terms of the global sums added to `share` if given. Specialised on the contact model and the tensile clip so that the inner loop has no
/// branch on the law; the arithmetic is symmetric in a and b, so the pair gives the same bits from either side.
template <ContactModel Model, bool Tensile>
[[gnu::always_inline]] inline bool pair(const DemParticles& p, const Vec3& L, const Vec3& rate, double E, double zeta, std::uint32_t a,
                 std::uint32_t b, const PairConstants& k_ab, Vec3& fn, double* share, double* f_out = nullptr) {
  const double lx = PeriodicCell::image(p.s[b][0] - p.s[a][0]) * L[0];
  const double ly = PeriodicCell::image(p.s[b][1] - p.s[a][1]) * L[1];
  const double lz = PeriodicCell::image(p.s[b][2] - p.s[a][2]) * L[2];
  const double dist2 = lx * lx + ly * ly + lz * lz;
  const double contact = k_ab.contact;
  if (dist2 >= contact * contact) {
    fn = {0.0, 0.0, 0.0};
    if (f_out) *f_out = 0.0;
    return false;
  }
  const double dist = std::sqrt(dist2);
  const double h = contact - dist;
  const double inv = 1.0 / dist;
  const double nx = lx * inv, ny = ly * inv, nz = lz * inv;
  const Vec3& ua = p.u[a];
  const Vec3& ub = p.u[b];
  double closing = 0.0;  // −(v_b − v_a)·n with v = u + ε̇ ∘ r
  closing -= (ub[0] - ua[0] + rate[0] * lx) * nx;
  closing -= (ub[1] - ua[1] + rate[1] * ly) * ny;
  closing -= (ub[2] - ua[2] + rate[2] * lz) * nz;
  double kn, cn;
  const double f = ContactLaw::force_of<Model, Tensile>(E, zeta, h, closing, k_ab.root_mass, k_ab.radius, kn, cn);
  fn = {f * nx, f * ny, f * nz};
  if (f_out) *f_out = f;
  if (share) {
    const double fl = f * dist;
    share[0] += fl * nx * nx, share[1] += fl * ny * ny, share[2] += fl * nz * nz;
    share[3] += fl * nx * ny, share[4] += fl * nx * nz, share[5] += fl * ny * nz;
    const double ax = lx * lx * nx * nx, ay = ly * ly * ny * ny, az = lz * lz * nz * nz;  // (l_a n_a)²
    share[6] += kn * ax, share[7] += kn * ay, share[8] += kn * az;
    share[9] += cn * ax, share[10] += cn * ay, share[11] += cn * az;
  }
  return true;
}

template <ContactModel Model, bool Tensile>
GrainSums forces(DemParticles& p, const PeriodicCell& cell, const NeighbourList& list, const ContactLaw& law,
                 std::vector<Vec3>& pair_force) {
  GrainSums sums;
  auto& v = sums.v;
  const Vec3 L = cell.length, rate = cell.strain_rate;
  const double E = law.stiffness, zeta = law.damping_ratio;
  const std::size_t n_pairs = list.pair_count();
  pair_force.resize(n_pairs);
  std::size_t touching = 0;
  FixedRowSums<GrainSums::kSize> rows;
  auto constants = [&](std::size_t q) { return PairConstants{list.pair_contact(q), list.pair_root_mass(q), list.pair_radius(q)}; };
  // Pass 1: each pair once. Pairs of owned a: a's share of the sums, rounded once per grain.
  for (std::size_t i = 0; i < p.owned; ++i) {
    double share[12] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    for (std::size_t q = list.pair_begin(i); q < list.pair_begin(i + 1); ++q)
      touching += pair<Model, Tensile>(p, L, rate, E, zeta, i, list.pair_b(q), constants(q), pair_force[q], share) *
                  (1 + (list.pair_b(q) < p.owned));
    const double m = p.mass[i];
    const Vec3& u = p.u[i];
    const double terms[GrainSums::kSize] = {share[0], share[1], share[2], share[3], share[4], share[5],
                                            share[6], share[7], share[8],
                                            m * u[0] * u[0], m * u[1] * u[1], m * u[2] * u[2],
                                            m * u[0] * u[1], m * u[0] * u[2], m * u[1] * u[2],
                                            share[9], share[10], share[11]};
    rows.add(terms);
  }
  for (std::size_t c = 0; c < GrainSums::kSize; ++c) v[c] = rows.total(c);
  for (std::size_t q = list.pair_begin(p.owned); q < n_pairs; ++q)  // ghost a: a's owner counts the sums
    touching += pair<Model, Tensile>(p, L, rate, E, zeta, list.pair_a(q), list.pair_b(q), constants(q), pair_force[q], nullptr);
  sums.contacts = touching;
  // Pass 2: each owned grain sums its pairs in partner-gid order (−f n on a, +f n on b). Apart pairs add ±0,
  // which leaves any sum unchanged (it starts at +0), so the result is that of the touching pairs alone, in gid
  // order, whatever the list holds beyond them. No branch: the side is a factor ±1, an exact multiplication.
  for (std::size_t i = 0; i < p.owned; ++i) {
    double fx = 0.0, fy = 0.0, fz = 0.0;
    for (std::size_t k = list.begin(i); k < list.end(i); ++k) {
      const std::uint32_t e = list.entry_pair(k);
      const Vec3& f = pair_force[e & ~NeighbourList::kSideB];
      const double side = (e & NeighbourList::kSideB) ? 1.0 : -1.0;
      fx += side * f[0], fy += side * f[1], fz += side * f[2];
    }
    p.force[i] = {fx, fy, fz};
  }
  return sums;
}
}  // namespace

double pair_force(const DemParticles& p, const PeriodicCell& cell, const ContactLaw& law, std::uint32_t i,
                  std::uint32_t j) {
  Vec3 fn;
  double f = 0.0;
  const double E = law.stiffness, zeta = law.damping_ratio;
  const PairConstants c = pair_constants(p, i, j);
  if (law.model == ContactModel::linear) {
    if (law.tensile_viscous) pair<ContactModel::linear, true>(p, cell.length, cell.strain_rate, E, zeta, i, j, c, fn, nullptr, &f);
    else pair<ContactModel::linear, false>(p, cell.length, cell.strain_rate, E, zeta, i, j, c, fn, nullptr, &f);
  } else {
    if (law.tensile_viscous) pair<ContactModel::hertz, true>(p, cell.length, cell.strain_rate, E, zeta, i, j, c, fn, nullptr, &f);
    else pair<ContactModel::hertz, false>(p, cell.length, cell.strain_rate, E, zeta, i, j, c, fn, nullptr, &f);
  }
  return f;
}

GrainSums compute_contact_forces(DemParticles& p, const PeriodicCell& cell, const NeighbourList& list,
                                 const ContactLaw& law) {
  // Per-pair scratch, kept between calls (one thread per rank).
  static thread_local std::vector<Vec3> pair_force;
  if (law.model == ContactModel::linear)
    return law.tensile_viscous ? forces<ContactModel::linear, true>(p, cell, list, law, pair_force)
                               : forces<ContactModel::linear, false>(p, cell, list, law, pair_force);
  return law.tensile_viscous ? forces<ContactModel::hertz, true>(p, cell, list, law, pair_force)
                             : forces<ContactModel::hertz, false>(p, cell, list, law, pair_force);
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

Eigen::Matrix3d GrainSums::kinetic(double volume) const { return symmetric(v, kKinetic, 1.0 / volume); }

Eigen::Vector3d GrainSums::stiffness(double volume) const {
  return Eigen::Vector3d(from_fixed(v[kStiffness]), from_fixed(v[kStiffness + 1]), from_fixed(v[kStiffness + 2])) /
         volume;
}

Eigen::Vector3d GrainSums::viscosity(double volume) const {
  return Eigen::Vector3d(from_fixed(v[kViscosity]), from_fixed(v[kViscosity + 1]), from_fixed(v[kViscosity + 2])) /
         volume;
}

}  // namespace phistar::engine::dem
