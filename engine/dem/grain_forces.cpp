// SPDX-License-Identifier: MIT
#include "dem/grain_forces.hpp"

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace phistar::engine::dem {

namespace {
constexpr std::size_t G = PairSlots::kBlockGrains;
static_assert(NeighbourList::kSideB == 1u << 31, "the side is the entry's top bit");

[[gnu::always_inline]] inline void store(DemParticles& p, const std::uint32_t* grain,
                                         const double* x, const double* y, const double* z) {
  for (std::size_t g = 0; g < G; ++g)
    if (grain[g] != PairSlots::kNoGrain) p.force[grain[g]] = {x[g], y[g], z[g]};
}
}  // namespace

void sum_grain_forces_portable(const PairSlots& slots, const PairForces& forces, DemParticles& p) {
  const std::uint32_t* entry = slots.block_entry.data();
  const double *fx = forces.x.data(), *fy = forces.y.data(), *fz = forces.z.data();
  for (std::size_t block = 0; block < slots.block_length.size(); ++block) {
    double x[G] = {}, y[G] = {}, z[G] = {};
    for (std::uint32_t j = 0; j < slots.block_length[block]; ++j, entry += G)
#pragma omp simd
      for (std::size_t g = 0; g < G; ++g) {
        const std::uint32_t e = entry[g], q = e & ~NeighbourList::kSideB;
        // ±1 from arithmetic, not a select: GCC made a select a branch on the side bit, which is
        // random (a mispredicted branch per few entries once cost these sums twice their time at N
        // = 35 k).
        const double side = static_cast<double>(static_cast<int>(e >> 31) * 2 - 1);
        x[g] += side * fx[q], y[g] += side * fy[q], z[g] += side * fz[q];
      }
    store(p, &slots.block_grain[G * block], x, y, z);
  }
}

void sum_grain_forces(const PairSlots& slots, const PairForces& forces, DemParticles& p) {
#if defined(__AVX512F__)
  // The portable loop keeps its eight sums in memory (a store and a load in every chain, and
  // four-wide gathers); here they stay in registers: +5 % for the whole step at N = 35 k, +2 % at
  // 2916 (RESULTS.md).
  static_assert(G == 8, "one 512-bit vector of doubles per component");
  const std::uint32_t* entry = slots.block_entry.data();
  const double *fx = forces.x.data(), *fy = forces.y.data(), *fz = forces.z.data();
  const __m256i low = _mm256_set1_epi32(0x7fffffff), one = _mm256_set1_epi32(1);
  const __m512d zero = _mm512_setzero_pd();
  for (std::size_t block = 0; block < slots.block_length.size(); ++block) {
    __m512d x = zero, y = zero, z = zero;
    for (std::uint32_t j = 0; j < slots.block_length[block]; ++j, entry += G) {
      const __m256i e = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(entry));
      const __m256i q = _mm256_and_si256(e, low);  // < 2³¹: the signed 32-bit indices of the gather
      const __m256i side32 =
          _mm256_sub_epi32(_mm256_slli_epi32(_mm256_srli_epi32(e, 31), 1), one);  // ±1
      const __m512d side = _mm512_maskz_cvtepi32_pd(0xff, side32);
      x = _mm512_add_pd(x, _mm512_mul_pd(side, _mm512_mask_i32gather_pd(zero, 0xff, q, fx, 8)));
      y = _mm512_add_pd(y, _mm512_mul_pd(side, _mm512_mask_i32gather_pd(zero, 0xff, q, fy, 8)));
      z = _mm512_add_pd(z, _mm512_mul_pd(side, _mm512_mask_i32gather_pd(zero, 0xff, q, fz, 8)));
    }
    alignas(64) double tx[G], ty[G], tz[G];
    _mm512_store_pd(tx, x), _mm512_store_pd(ty, y), _mm512_store_pd(tz, z);
    store(p, &slots.block_grain[G * block], tx, ty, tz);
  }
#else
  sum_grain_forces_portable(slots, forces, p);
#endif
}

}  // namespace phistar::engine::dem
