// SPDX-License-Identifier: MIT
#include "ls/event_driven.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "ls/collision_time.hpp"

namespace phistar::engine {

namespace {
constexpr std::int32_t kShellEvent = -1;

/// Minimum image of a difference known to lie within (−L, L): two compares instead of a libm
/// rounding call.
inline double wrap(double d, double box, double half) {
  if (d > half) return d - box;
  if (d < -half) return d + box;
  return d;
}
/// wrap() without branches, for loops whose pairs cross the box edge at random: d − box·{1, 0, −1},
/// the same value as wrap() for every d (x − (+0) = x, −0 included).
inline double wrap_arithmetic(double d, double box, double half) {
  return d - box * static_cast<double>(static_cast<int>(d > half) - static_cast<int>(d < -half));
}
}  // namespace

JammedError::JammedError(double phi_now, double z, double target)
    : std::runtime_error("the growth jammed at phi = " + std::to_string(phi_now) +
                         " (Z = PV/NkT = " + std::to_string(z) + ") before reaching phi1 = " +
                         std::to_string(target) + "; lower the target or the growth rate"),
      phi(phi_now) {}

EventDrivenMd::EventDrivenMd(const HardSphereState& s, EdmdOptions options)
    : options_(options),
      box_(s.box),
      inv_box_(1.0 / s.box),
      half_box_(0.5 * s.box),
      n_(s.size()),
      tree_(s.size()) {
  if (n_ < 2) throw std::invalid_argument("event-driven dynamics needs at least two grains");
  if (!(options_.skin > 0.0)) throw std::invalid_argument("skin must be positive");
  p_.resize(n_);
  base_ = s.diameter;
  mass_ = s.masses(options_.masses);
  inv_mass_.resize(n_);
  species_ = s.species;
  id_ = s.id;
  for (std::size_t i = 0; i < n_; ++i) {
    p_[i].x = s.position[i][0], p_[i].y = s.position[i][1], p_[i].z = s.position[i][2];
    p_[i].vx = s.velocity[i][0], p_[i].vy = s.velocity[i][1], p_[i].vz = s.velocity[i][2];
    inv_mass_[i] = 1.0 / mass_[i];
    p_[i].t = 0.0;
    p_[i].half_base = 0.5 * base_[i];
  }
  base_min_ = *std::min_element(base_.begin(), base_.end());
  base_max_ = *std::max_element(base_.begin(), base_.end());
  double vol = 0.0;
  for (double b : base_) vol += b * b * b;
  phi_unit_ = vol * std::numbers::pi / 6.0 / (box_ * box_ * box_);
  ke_ = kinetic_energy();
  ke_target_ = ke_;
  if (!(ke_ > 0.0))
    throw std::invalid_argument("event-driven dynamics needs a positive kinetic energy");
  const auto n_species =
      static_cast<std::size_t>(*std::max_element(species_.begin(), species_.end())) + 1;
  grids_.resize(n_species);
  cx_.resize(n_), cy_.resize(n_), cz_.resize(n_), shell_.resize(n_);
  nbr_.resize(n_);
  cell_.assign(n_, -1), slot_.assign(n_, -1);
  partner_.assign(n_, kShellEvent);
  partner_count_.assign(n_, 0);
  count_.assign(n_, 0);
  check_box(1.0);
  build_all_shells();
  predict_all();
}

void EventDrivenMd::set_growth_rate(double gamma) {
  if (gamma < 0.0) throw std::invalid_argument("growth rate must be ≥ 0");
  synchronise();
  // γ is a ratio of speeds: d(d_min)/dt over the thermal speed sqrt(kT0/m_min) (m_min = 1).
  g_ = gamma * std::sqrt(ke_target_ / (1.5 * static_cast<double>(n_))) / base_min_;
  predict_all();
}

void EventDrivenMd::check_box(double scale) const {
  // Shell overlap must be decided by a unique minimum image: two largest shells must fit in half
  // the box.
  const double reach = 2.0 * (0.5 * base_max_ + options_.skin * base_min_) * scale;
  if (2.0 * reach >= box_)
    throw std::invalid_argument(
        "periodic box too small: L = " + std::to_string(box_ / (base_min_ * scale)) +
        " smallest diameters cannot hold two shells of the largest grains; use more grains");
}

// ---------------------------------------------------------------- clock and particles

void EventDrivenMd::advance(std::size_t i) {
  const double dt = now_ - p_[i].t;
  p_[i].x += p_[i].vx * dt, p_[i].y += p_[i].vy * dt, p_[i].z += p_[i].vz * dt;
  p_[i].t = now_;
}

void EventDrivenMd::advance_clock(double t) {
  const double kt_dt = (t - now_) * ke_ / (1.5 * static_cast<double>(n_));
  kt_time_ += kt_dt;
  block_kt_time_ += kt_dt;
  now_ = t;
}

double EventDrivenMd::synchronise() {
  for (std::size_t i = 0; i < n_; ++i) advance(i);
  s_ref_ = scale_at(now_);
  tree_.shift(now_);
  for (Body& b : p_) b.t = 0.0;
  const double shift = now_;
  now_ = 0.0;
  return shift;
}

// ---------------------------------------------------------------- prediction

void EventDrivenMd::predict(std::size_t i) {
  const double dti = now_ - p_[i].t;
  const double xi = p_[i].x + p_[i].vx * dti, yi = p_[i].y + p_[i].vy * dti,
               zi = p_[i].z + p_[i].vz * dti;
  const double vxi = p_[i].vx, vyi = p_[i].vy, vzi = p_[i].vz;
  const double s = scale_at(now_);
  const double half_bi = 0.5 * base_[i];
  const double px = xi - cx_[i], py = yi - cy_[i], pz = zi - cz_[i];
  double best =
      shell_exit_time(px * vxi + py * vyi + pz * vzi, px * px + py * py + pz * pz,
                      vxi * vxi + vyi * vyi + vzi * vzi, shell_[i] - half_bi * s, half_bi * g_);
  std::int32_t partner = kShellEvent;
  // Two passes: every neighbour's collision time across vector lanes (collision_time_of: the same
  // bits as collision_time without its random branches), then the earliest in list order with the
  // pruning test, which depends on the running best — a pair it prunes is never computed by a
  // scalar search either, so round-off and ties pick the same partner as one.
  const std::uint32_t* nbr = nbr_[i].data();
  const std::size_t m = nbr_[i].size();
  if (lane_.size() < 4 * m) lane_.resize(4 * m + 64);
  double* lane_t = lane_.data();
  double* lane_b = lane_t + m;
  double* lane_c = lane_b + m;
  double* lane_a = lane_c + m;
  const Body* body = p_.data();
  const double box = box_, half_box = half_box_, now = now_, g = g_;
#pragma omp simd
  for (std::size_t k = 0; k < m; ++k) {
    const Body& pj = body[nbr[k]];
    const double dtj = now - pj.t;
    const double dx = wrap_arithmetic(pj.x + pj.vx * dtj - xi, box, half_box);
    const double dy = wrap_arithmetic(pj.y + pj.vy * dtj - yi, box, half_box);
    const double dz = wrap_arithmetic(pj.z + pj.vz * dtj - zi, box, half_box);
    const double dvx = pj.vx - vxi, dvy = pj.vy - vyi, dvz = pj.vz - vzi;
    const double half_sum = half_bi + pj.half_base;
    const double sigma = half_sum * s, a = half_sum * g;
    const double rv = dx * dvx + dy * dvy + dz * dvz;
    const double vv = dvx * dvx + dvy * dvy + dvz * dvz;
    const double rr = dx * dx + dy * dy + dz * dz;
    const double B = rv - sigma * a, C = rr - sigma * sigma, A = vv - a * a;  // collision_time's
    lane_t[k] = collision_time_of(B, C, A), lane_b[k] = B, lane_c[k] = C, lane_a[k] = A;
  }
  for (std::size_t k = 0; k < m; ++k) {
    // A ≥ 0: the pair outruns the growth; with C > 0 the quadratic is convex and its root lies
    // beyond C / (−2B), so a pair that cannot beat best is skipped (one receding faster than the
    // growth has t = kNever anyway).
    if (lane_a[k] >= 0.0 && lane_c[k] > 0.0 && lane_c[k] >= -2.0 * lane_b[k] * best) continue;
    if (lane_t[k] < best) best = lane_t[k], partner = static_cast<std::int32_t>(nbr[k]);
  }
  partner_[i] = partner;
  if (partner != kShellEvent) partner_count_[i] = count_[partner];
  tree_.update(i, now_ + best);
}

void EventDrivenMd::predict_all() {
  for (std::size_t i = 0; i < n_; ++i) predict(i);
}

// ---------------------------------------------------------------- collisions

void EventDrivenMd::collide(std::size_t i, std::size_t j) {
  advance(i), advance(j);
  double dx = p_[j].x - p_[i].x, dy = p_[j].y - p_[i].y, dz = p_[j].z - p_[i].z;
  dx = wrap(dx, box_, half_box_);
  dy = wrap(dy, box_, half_box_);
  dz = wrap(dz, box_, half_box_);
  const double dvx = p_[j].vx - p_[i].vx, dvy = p_[j].vy - p_[i].vy, dvz = p_[j].vz - p_[i].vz;
  const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double half_sum = 0.5 * (base_[i] + base_[j]);
  const double sigma = half_sum * scale_at(now_), a = half_sum * g_;
  // Impulse that reverses B = r·v − σa (the rate of r² − σ²), i.e. elastic in the frame of the
  // growing contact; reversing B rather than the gap rate guarantees the pair separates even when
  // round-off left it overlapped.
  const double B = dx * dvx + dy * dvy + dz * dvz - sigma * a;
  const double du = -2.0 * B / r;
  const double m_eff = 1.0 / (inv_mass_[i] + inv_mass_[j]);
  const double J = m_eff * du;
  const double nx = dx / r, ny = dy / r, nz = dz / r;
  const double u = (dx * dvx + dy * dvy + dz * dvz) / r;
  p_[i].vx -= J * inv_mass_[i] * nx, p_[i].vy -= J * inv_mass_[i] * ny,
      p_[i].vz -= J * inv_mass_[i] * nz;
  p_[j].vx += J * inv_mass_[j] * nx, p_[j].vy += J * inv_mass_[j] * ny,
      p_[j].vz += J * inv_mass_[j] * nz;
  ke_ += J * (u + 0.5 * du);
  virial_ += J * r;
  block_virial_ += J * r;
  ++count_[i], ++count_[j];
  ++counters_.collisions;
}

// ---------------------------------------------------------------- neighbour shells and grids

double EventDrivenMd::skin_now() const {
  const double s = scale_at(now_);
  const double skin =
      std::max(options_.skin, options_.dilute_skin / packing_fraction()) * base_min_ * s;
  // Two of the largest shells must fit in half the box (unique minimum image); check_box()
  // guarantees that the plain skin does, so only the dilute enlargement can need this cap.
  const double cap = 0.25 * box_ - 0.5 * base_max_ * s;
  return std::max(options_.skin * base_min_ * s, std::min(skin, cap));
}

void EventDrivenMd::refresh_shells_if_skin_shrank() {
  // Shells and grid cells sized in a dilute stage would stay oversized as Φ rises; renew them all
  // once the skin has shrunk by a fifth (a handful of times per growth run).
  if (skin_now() < 0.8 * skin_built_) build_all_shells();
}

void EventDrivenMd::grid_insert(std::size_t i) {
  Grid& g = grids_[species_[i]];
  auto c = [&](double v) { return std::min(g.n - 1, static_cast<int>(v * inv_box_ * g.n)); };
  const std::int32_t cell = (c(cx_[i]) * g.n + c(cy_[i])) * g.n + c(cz_[i]);
  auto& entries = g.cells[cell];
  cell_[i] = cell;
  slot_[i] = static_cast<std::int32_t>(entries.size());
  entries.push_back({cx_[i], cy_[i], cz_[i], shell_[i], static_cast<std::uint32_t>(i)});
  g.max_shell = std::max(g.max_shell, shell_[i]);
}

void EventDrivenMd::grid_remove(std::size_t i) {
  auto& entries = grids_[species_[i]].cells[cell_[i]];
  const auto slot = static_cast<std::size_t>(slot_[i]);
  entries[slot] = entries.back();
  slot_[entries[slot].id] = static_cast<std::int32_t>(slot);
  entries.pop_back();
  cell_[i] = slot_[i] = -1;
}

void EventDrivenMd::rebuild_grid(std::size_t k) {
  Grid& g = grids_[k];
  g.max_shell = 0.0;
  for (std::size_t i = 0; i < n_; ++i)
    if (static_cast<std::size_t>(species_[i]) == k) g.max_shell = std::max(g.max_shell, shell_[i]);
  // Cells of one shell diameter, searched ±1 (27 cells): cells of one radius searched ±2 (corners
  // skipped) scan ~40 % less volume, but visit ~3× more cells, and a visited cell's two dependent
  // loads cost more than the candidates saved (bench_ls +9–13 %, RESULTS.md, ninth session). 5 %
  // head-room so that growth does not force a rebuild at the next shell event.
  g.n = std::max(1, static_cast<int>(std::floor(box_ / (2.0 * g.max_shell * 1.05))));
  g.cell = box_ / g.n;
  g.cells.assign(static_cast<std::size_t>(g.n) * g.n * g.n, {});
  for (std::size_t i = 0; i < n_; ++i)
    if (static_cast<std::size_t>(species_[i]) == k) grid_insert(i);
  ++counters_.grid_rebuilds;
}

void EventDrivenMd::link_neighbours_of(std::size_t i, bool only_higher) {
  const double ci[3] = {cx_[i], cy_[i], cz_[i]}, shell_i = shell_[i];
  constexpr int kMaxSpan = 64;
  for (const Grid& g : grids_) {
    if (g.cells.empty()) continue;
    const double range = shell_[i] + g.max_shell;
    const int reach = static_cast<int>(std::ceil(range / g.cell));
    // Per dimension: the wrapped cell coordinates to visit and the squared distance from c_i to
    // each slab, so that cells beyond `range` (the corners of the block) are skipped without a
    // modulo in the inner loops.
    int cell[3][kMaxSpan];
    double gap2[3][kMaxSpan];
    int span = 0;
    for (int d = 0; d < 3; ++d) {
      const int home = std::min(g.n - 1, static_cast<int>(ci[d] * inv_box_ * g.n));
      const bool all = 2 * reach + 1 >= g.n || 2 * reach + 1 > kMaxSpan;
      span = all ? g.n : 2 * reach + 1;
      for (int k = 0; k < span; ++k) {
        const int off = all ? k - home : k - reach;  // offset from the home cell, unwrapped
        int c = home + off;
        c += c < 0 ? g.n : 0;
        c -= c >= g.n ? g.n : 0;
        cell[d][k] = c;
        const double lo = (home + off) * g.cell - ci[d], hi = lo + g.cell;  // slab relative to c_i
        const double gap = all ? 0.0 : (lo > 0.0 ? lo : (hi < 0.0 ? -hi : 0.0));
        gap2[d][k] = gap * gap;
      }
    }
    const double range2 = range * range;
    for (int a = 0; a < span; ++a)
      for (int b = 0; b < span; ++b) {
        const double ab = gap2[0][a] + gap2[1][b];
        if (ab > range2) continue;
        const int row = (cell[0][a] * g.n + cell[1][b]) * g.n;
        for (int c = 0; c < span; ++c) {
          if (ab + gap2[2][c] > range2) continue;
          // One branch per candidate, on the answer (the eligibility tests and the wrap are
          // arithmetic: each was a branch taken at random, on the side of i a candidate's index
          // falls or of the box edge).
          for (const Grid::Entry& e : g.cells[row + cell[2][c]]) {
            const std::uint32_t j = e.id;
            const bool eligible = (j != i) & (!only_higher | (j > i));
            const double dx = wrap_arithmetic(e.x - ci[0], box_, half_box_),
                         dy = wrap_arithmetic(e.y - ci[1], box_, half_box_),
                         dz = wrap_arithmetic(e.z - ci[2], box_, half_box_);
            const double reach_ij = shell_i + e.shell;
            if (eligible & (dx * dx + dy * dy + dz * dz < reach_ij * reach_ij)) {
              nbr_[i].push_back(j);
              nbr_[j].push_back(static_cast<std::uint32_t>(i));
            }
          }
        }
      }
  }
}

void EventDrivenMd::build_all_shells() {
  const double s = scale_at(now_);
  const double skin = skin_now();
  skin_built_ = skin;
  for (std::size_t i = 0; i < n_; ++i) {
    advance(i);
    p_[i].x -= box_ * std::floor(p_[i].x * inv_box_);
    p_[i].y -= box_ * std::floor(p_[i].y * inv_box_);
    p_[i].z -= box_ * std::floor(p_[i].z * inv_box_);
    cx_[i] = p_[i].x, cy_[i] = p_[i].y, cz_[i] = p_[i].z;
    shell_[i] = 0.5 * base_[i] * s + skin;
    nbr_[i].clear();
  }
  for (std::size_t k = 0; k < grids_.size(); ++k) rebuild_grid(k);
  for (std::size_t i = 0; i < n_; ++i) link_neighbours_of(i, true);
}

void EventDrivenMd::rebuild_shell(std::size_t i) {
  advance(i);
  for (const std::uint32_t j : nbr_[i]) {
    auto& list = nbr_[j];
    auto it = std::find(list.begin(), list.end(), static_cast<std::uint32_t>(i));
    *it = list.back();
    list.pop_back();
  }
  nbr_[i].clear();
  grid_remove(i);
  p_[i].x -= box_ * std::floor(p_[i].x * inv_box_);
  p_[i].y -= box_ * std::floor(p_[i].y * inv_box_);
  p_[i].z -= box_ * std::floor(p_[i].z * inv_box_);
  cx_[i] = p_[i].x, cy_[i] = p_[i].y, cz_[i] = p_[i].z;
  shell_[i] = 0.5 * base_[i] * scale_at(now_) + skin_now();
  grid_insert(i);
  Grid& g = grids_[species_[i]];
  if (2.0 * g.max_shell > g.cell)
    rebuild_grid(static_cast<std::size_t>(species_[i]));  // keep the ±1 search
  link_neighbours_of(i, false);
  ++counters_.shell_rebuilds;
}

// ---------------------------------------------------------------- thermostat and main loop

double EventDrivenMd::rescale_temperature() {
  const double shift = synchronise();
  const double ke = kinetic_energy();
  const double f = std::sqrt(ke_target_ / ke);
  for (std::size_t i = 0; i < n_; ++i) p_[i].vx *= f, p_[i].vy *= f, p_[i].vz *= f;
  ke_ = ke_target_;
  ++counters_.rescales;
  refresh_shells_if_skin_shrank();
  predict_all();
  return shift;
}

void EventDrivenMd::set_progress(std::function<void()> report, double seconds) {
  progress_ = std::move(report), progress_seconds_ = seconds;
  progress_last_ = std::chrono::steady_clock::now();
}

void EventDrivenMd::poll_progress() {
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - progress_last_).count() < progress_seconds_) return;
  progress_last_ = now;
  progress_();
}

double EventDrivenMd::run(double t_stop, std::uint64_t max_collisions) {
  const double tol = options_.temperature_tolerance;
  std::uint32_t since_poll = 0;  // the clock is read every 2¹⁶ events (a few ms)
  while (counters_.collisions < max_collisions) {
    if (++since_poll == (1u << 16)) {
      since_poll = 0;
      if (progress_) poll_progress();
    }
    const std::size_t i = tree_.top();
    const double t = tree_.time(i);
    if (t > t_stop) {
      advance_clock(t_stop);
      return 0.0;
    }
    advance_clock(t);
    const std::int32_t p = partner_[i];
    if (p == kShellEvent) {
      rebuild_shell(i);
      predict(i);
    } else if (count_[p] != partner_count_[i]) {
      ++counters_.stale_events;
      predict(i);
    } else {
      collide(i, static_cast<std::size_t>(p));
      predict(i);
      predict(static_cast<std::size_t>(p));
      if (g_ > 0.0 && std::abs(ke_ / ke_target_ - 1.0) > tol)
        t_stop -= rescale_temperature();  // clock re-based
      if (counters_.collisions - block_start_ >= n_) {
        const double z = 1.0 + block_virial_ / (3.0 * static_cast<double>(n_) * block_kt_time_);
        block_start_ = counters_.collisions, block_virial_ = 0.0, block_kt_time_ = 0.0;
        if (g_ > 0.0 && z > options_.max_reduced_pressure) return z;
      }
    }
  }
  return 0.0;
}

void EventDrivenMd::run_collisions(std::uint64_t n) {
  run(kNever, counters_.collisions + n);
  synchronise();
}

void EventDrivenMd::grow_to(double phi) {
  if (!(g_ > 0.0)) throw std::invalid_argument("grow_to needs a positive growth rate");
  const double s_target = std::cbrt(phi / phi_unit_);
  if (!(s_target > s_ref_))
    throw std::invalid_argument("grow_to: target packing fraction is not above the current one");
  check_box(s_target);
  synchronise();
  const double t_end = (s_target - s_ref_) / g_;
  const double jammed_z = run(t_end, UINT64_MAX);
  synchronise();
  if (jammed_z > 0.0) throw JammedError(packing_fraction(), jammed_z, phi);
  s_ref_ = s_target;  // exact end point, free of the rounding of s_ref + g·t
}

// ---------------------------------------------------------------- observables

double EventDrivenMd::packing_fraction() const {
  const double s = scale_at(now_);
  return phi_unit_ * s * s * s;
}

double EventDrivenMd::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < n_; ++i)
    e += mass_[i] * (p_[i].vx * p_[i].vx + p_[i].vy * p_[i].vy + p_[i].vz * p_[i].vz);
  return 0.5 * e;
}

Vec3 EventDrivenMd::momentum() const {
  Vec3 p{0, 0, 0};
  for (std::size_t i = 0; i < n_; ++i)
    p[0] += mass_[i] * p_[i].vx, p[1] += mass_[i] * p_[i].vy, p[2] += mass_[i] * p_[i].vz;
  return p;
}

double EventDrivenMd::momentum_scale() const {
  double p = 0.0;
  for (std::size_t i = 0; i < n_; ++i)
    p += mass_[i] * std::sqrt(p_[i].vx * p_[i].vx + p_[i].vy * p_[i].vy + p_[i].vz * p_[i].vz);
  return p;
}

double EventDrivenMd::collisions_per_particle() const {
  return static_cast<double>(counters_.collisions) / static_cast<double>(n_);
}

double EventDrivenMd::mean_neighbours() const {
  std::size_t total = 0;
  for (const auto& list : nbr_) total += list.size();
  return static_cast<double>(total) / static_cast<double>(n_);
}

void EventDrivenMd::reset_virial() { virial_ = 0.0, kt_time_ = 0.0; }

double EventDrivenMd::reduced_pressure() const {
  if (!(kt_time_ > 0.0)) return 1.0;
  return 1.0 + virial_ / (3.0 * static_cast<double>(n_) * kt_time_);
}

HardSphereState EventDrivenMd::state() const {
  HardSphereState s;
  s.box = box_;
  s.position.resize(n_), s.velocity.resize(n_), s.diameter.resize(n_);
  s.species = species_;
  s.id = id_;
  const double scale = scale_at(now_);
  for (std::size_t i = 0; i < n_; ++i) {
    const double dt = now_ - p_[i].t;
    double p[3] = {p_[i].x + p_[i].vx * dt, p_[i].y + p_[i].vy * dt, p_[i].z + p_[i].vz * dt};
    for (int k = 0; k < 3; ++k) {
      p[k] -= box_ * std::floor(p[k] * inv_box_);
      if (p[k] >= box_) p[k] = 0.0;  // -1e-17 wraps to L by rounding
      s.position[i][k] = p[k];
    }
    s.velocity[i] = {p_[i].vx, p_[i].vy, p_[i].vz};
    s.diameter[i] = base_[i] * scale;
  }
  return s;
}

}  // namespace phistar::engine
