#include "iaofc/fuzzy/aggregate.hpp"

#include "iaofc/core/cpu.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define IAOFC_X86_KERNELS 1
#endif

namespace iaofc::fuzzy::detail {

#ifdef IAOFC_X86_KERNELS
bool aggregate_max_min_available() { return true; }

// Block sums are formed as (v_i + v_{i+4}) pairs, then lanes (0+1) + (2+3), in both kernels.
void aggregate_max_min_baseline(const AggregateArgs& a) {
  const __m128d z = _mm_setzero_pd();
  for (std::size_t j0 = 0; j0 < a.stride; j0 += 8) {
    __m128d l[4] = {z, z, z, z}, u[4] = {z, z, z, z};
    for (std::size_t q = 0; q < a.items; ++q) {
      const std::size_t off = static_cast<std::size_t>(a.curve[q]) * a.stride + j0;
      const __m128d fu = _mm_set1_pd(a.fup[q]), fl = _mm_set1_pd(a.flo[q]);
      for (int p = 0; p < 4; ++p) {
        u[p] = _mm_max_pd(u[p], _mm_min_pd(fu, _mm_loadu_pd(a.SU + off + 2 * p)));
        l[p] = _mm_max_pd(l[p], _mm_min_pd(fl, _mm_loadu_pd(a.SL + off + 2 * p)));
      }
    }
    __m128d yl[4], yu[4];
    for (int p = 0; p < 4; ++p) {
      _mm_storeu_pd(a.AU + j0 + 2 * p, u[p]);
      _mm_storeu_pd(a.AL + j0 + 2 * p, l[p]);
      const __m128d y = _mm_loadu_pd(a.Y + j0 + 2 * p);
      yl[p] = _mm_mul_pd(y, l[p]);
      yu[p] = _mm_mul_pd(y, u[p]);
    }
    // Lanes {0,1} and {2,3} of the 4-wide pair sums v_i + v_{i+4}.
    const __m128d A01 = _mm_add_pd(yl[0], yl[2]), A23 = _mm_add_pd(yl[1], yl[3]);
    const __m128d B01 = _mm_add_pd(l[0], l[2]), B23 = _mm_add_pd(l[1], l[3]);
    const __m128d C01 = _mm_add_pd(yu[0], yu[2]), C23 = _mm_add_pd(yu[1], yu[3]);
    const __m128d D01 = _mm_add_pd(u[0], u[2]), D23 = _mm_add_pd(u[1], u[3]);
    const __m128d AB01 = _mm_add_pd(_mm_unpacklo_pd(A01, B01), _mm_unpackhi_pd(A01, B01));
    const __m128d AB23 = _mm_add_pd(_mm_unpacklo_pd(A23, B23), _mm_unpackhi_pd(A23, B23));
    const __m128d CD01 = _mm_add_pd(_mm_unpacklo_pd(C01, D01), _mm_unpackhi_pd(C01, D01));
    const __m128d CD23 = _mm_add_pd(_mm_unpacklo_pd(C23, D23), _mm_unpackhi_pd(C23, D23));
    double* b = a.bs + 4 * (j0 / 8);
    _mm_storeu_pd(b, _mm_add_pd(AB01, AB23));
    _mm_storeu_pd(b + 2, _mm_add_pd(CD01, CD23));
  }
}

__attribute__((target("avx2"))) void aggregate_max_min_avx2(const AggregateArgs& a) {
  const __m256d z = _mm256_setzero_pd();
  for (std::size_t j0 = 0; j0 < a.stride; j0 += 8) {
    __m256d l0 = z, l1 = z, u0 = z, u1 = z;
    for (std::size_t q = 0; q < a.items; ++q) {
      const std::size_t off = static_cast<std::size_t>(a.curve[q]) * a.stride + j0;
      const __m256d fu = _mm256_set1_pd(a.fup[q]), fl = _mm256_set1_pd(a.flo[q]);
      u0 = _mm256_max_pd(u0, _mm256_min_pd(fu, _mm256_loadu_pd(a.SU + off)));
      u1 = _mm256_max_pd(u1, _mm256_min_pd(fu, _mm256_loadu_pd(a.SU + off + 4)));
      l0 = _mm256_max_pd(l0, _mm256_min_pd(fl, _mm256_loadu_pd(a.SL + off)));
      l1 = _mm256_max_pd(l1, _mm256_min_pd(fl, _mm256_loadu_pd(a.SL + off + 4)));
    }
    _mm256_storeu_pd(a.AU + j0, u0);
    _mm256_storeu_pd(a.AU + j0 + 4, u1);
    _mm256_storeu_pd(a.AL + j0, l0);
    _mm256_storeu_pd(a.AL + j0 + 4, l1);
    const __m256d y0 = _mm256_loadu_pd(a.Y + j0), y1 = _mm256_loadu_pd(a.Y + j0 + 4);
    // No FMA: the products are rounded like the baseline kernel's.
    const __m256d A = _mm256_add_pd(_mm256_mul_pd(y0, l0), _mm256_mul_pd(y1, l1));
    const __m256d B = _mm256_add_pd(l0, l1);
    const __m256d C = _mm256_add_pd(_mm256_mul_pd(y0, u0), _mm256_mul_pd(y1, u1));
    const __m256d D = _mm256_add_pd(u0, u1);
    const __m256d h1 = _mm256_hadd_pd(A, B), h2 = _mm256_hadd_pd(C, D);  // [A01 B01 A23 B23]
    const __m256d lo = _mm256_permute2f128_pd(h1, h2, 0x20);              // [A01 B01 C01 D01]
    const __m256d hi = _mm256_permute2f128_pd(h1, h2, 0x31);              // [A23 B23 C23 D23]
    _mm256_storeu_pd(a.bs + 4 * (j0 / 8), _mm256_add_pd(lo, hi));
  }
}

void aggregate_max_min(const AggregateArgs& a) {
  if (core::cpu_has_avx2())
    aggregate_max_min_avx2(a);
  else
    aggregate_max_min_baseline(a);
}
#else
bool aggregate_max_min_available() { return false; }
void aggregate_max_min_baseline(const AggregateArgs&) {}
void aggregate_max_min_avx2(const AggregateArgs&) {}
void aggregate_max_min(const AggregateArgs&) {}
#endif

}  // namespace iaofc::fuzzy::detail
