#include "iaofc/fuzzy/aggregate.hpp"

#include <type_traits>

#include "iaofc/core/cpu.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define IAOFC_X86_KERNELS 1
#endif

namespace iaofc::fuzzy::detail {

#ifdef IAOFC_X86_KERNELS

// Per block of 8 points, every item folded into accumulators held in registers: u = max(u,
// min(fu, SU)), l likewise, items in order. Up to kUnroll items are unrolled, their firing
// broadcast once and kept in registers; more items take the same operations in a loop.
// Block sums are formed as (v_i + v_{i+4}) pairs, then lanes (0+1) + (2+3), in both kernels;
// the totals add the block sums up in block order (as a scalar loop over bs would).
// The arguments are copied to locals: the unaligned stores may alias anything (__m128d_u),
// so pointers read through `a` would be reloaded after every store.
namespace {
constexpr std::size_t kUnroll = 8;

template <class F>
Sums dispatch_items(std::size_t items, F&& f) {
  switch (items) {
    case 1: return f(std::integral_constant<std::size_t, 1>{});
    case 2: return f(std::integral_constant<std::size_t, 2>{});
    case 3: return f(std::integral_constant<std::size_t, 3>{});
    case 4: return f(std::integral_constant<std::size_t, 4>{});
    case 5: return f(std::integral_constant<std::size_t, 5>{});
    case 6: return f(std::integral_constant<std::size_t, 6>{});
    case 7: return f(std::integral_constant<std::size_t, 7>{});
    case 8: return f(std::integral_constant<std::size_t, 8>{});
    default: return f(std::integral_constant<std::size_t, 0>{});  // 0 or > kUnroll: looped
  }
}
static_assert(kUnroll == 8, "dispatch_items unrolls up to 8 items");

// N > 0: exactly N items, unrolled; N == 0: a.items items, looped.
template <std::size_t N>
Sums max_min_baseline(const AggregateArgs& a) {
  constexpr std::size_t M = N ? N : 1;
  const std::size_t stride = a.stride, items = a.items;
  double* const AL = a.AL;
  double* const AU = a.AU;
  const double* const Y = a.Y;
  double* const bs = a.bs;
  const int* const curve = a.curve;
  const double *const flo = a.flo, *const fup = a.fup, *const SL = a.SL, *const SU = a.SU;
  __m128d gu[M], gl[M];
  const double *pu[M], *pl[M];
  if (N)
    for (std::size_t q = 0; q < N; ++q) {
      gu[q] = _mm_set1_pd(fup[q]);
      gl[q] = _mm_set1_pd(flo[q]);
      pu[q] = SU + static_cast<std::size_t>(curve[q]) * stride;
      pl[q] = SL + static_cast<std::size_t>(curve[q]) * stride;
    }
  const __m128d z = _mm_setzero_pd();
  __m128d t0 = z, t1 = z;
  for (std::size_t j0 = 0; j0 < stride; j0 += 8) {
    __m128d l[4] = {z, z, z, z}, u[4] = {z, z, z, z};
    if (N) {
      for (std::size_t q = 0; q < N; ++q)
        for (int p = 0; p < 4; ++p) {
          u[p] = _mm_max_pd(u[p], _mm_min_pd(gu[q], _mm_loadu_pd(pu[q] + j0 + 2 * p)));
          l[p] = _mm_max_pd(l[p], _mm_min_pd(gl[q], _mm_loadu_pd(pl[q] + j0 + 2 * p)));
        }
    } else {
      for (std::size_t q = 0; q < items; ++q) {
        const std::size_t off = static_cast<std::size_t>(curve[q]) * stride + j0;
        const __m128d fu = _mm_set1_pd(fup[q]), fl = _mm_set1_pd(flo[q]);
        for (int p = 0; p < 4; ++p) {
          u[p] = _mm_max_pd(u[p], _mm_min_pd(fu, _mm_loadu_pd(SU + off + 2 * p)));
          l[p] = _mm_max_pd(l[p], _mm_min_pd(fl, _mm_loadu_pd(SL + off + 2 * p)));
        }
      }
    }
    __m128d yl[4], yu[4];
    for (int p = 0; p < 4; ++p) {
      _mm_storeu_pd(AU + j0 + 2 * p, u[p]);
      _mm_storeu_pd(AL + j0 + 2 * p, l[p]);
      const __m128d y = _mm_loadu_pd(Y + j0 + 2 * p);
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
    const __m128d AB = _mm_add_pd(AB01, AB23), CD = _mm_add_pd(CD01, CD23);
    double* b = bs + 4 * (j0 / 8);
    _mm_storeu_pd(b, AB);
    _mm_storeu_pd(b + 2, CD);
    t0 = _mm_add_pd(t0, AB);
    t1 = _mm_add_pd(t1, CD);
  }
  double r[4];
  _mm_storeu_pd(r, t0);
  _mm_storeu_pd(r + 2, t1);
  return Sums{r[0], r[1], r[2], r[3]};
}

template <std::size_t N>
__attribute__((target("avx2"))) Sums max_min_avx2(const AggregateArgs& a) {
  constexpr std::size_t M = N ? N : 1;
  const std::size_t stride = a.stride, items = a.items;
  double* const AL = a.AL;
  double* const AU = a.AU;
  const double* const Y = a.Y;
  double* const bs = a.bs;
  const int* const curve = a.curve;
  const double *const flo = a.flo, *const fup = a.fup, *const SL = a.SL, *const SU = a.SU;
  __m256d gu[M], gl[M];
  const double *pu[M], *pl[M];
  if (N)
    for (std::size_t q = 0; q < N; ++q) {
      gu[q] = _mm256_set1_pd(fup[q]);
      gl[q] = _mm256_set1_pd(flo[q]);
      pu[q] = SU + static_cast<std::size_t>(curve[q]) * stride;
      pl[q] = SL + static_cast<std::size_t>(curve[q]) * stride;
    }
  const __m256d z = _mm256_setzero_pd();
  __m256d t = z;
  for (std::size_t j0 = 0; j0 < stride; j0 += 8) {
    __m256d l0 = z, l1 = z, u0 = z, u1 = z;
    if (N) {
      for (std::size_t q = 0; q < N; ++q) {
        u0 = _mm256_max_pd(u0, _mm256_min_pd(gu[q], _mm256_loadu_pd(pu[q] + j0)));
        u1 = _mm256_max_pd(u1, _mm256_min_pd(gu[q], _mm256_loadu_pd(pu[q] + j0 + 4)));
        l0 = _mm256_max_pd(l0, _mm256_min_pd(gl[q], _mm256_loadu_pd(pl[q] + j0)));
        l1 = _mm256_max_pd(l1, _mm256_min_pd(gl[q], _mm256_loadu_pd(pl[q] + j0 + 4)));
      }
    } else {
      for (std::size_t q = 0; q < items; ++q) {
        const std::size_t off = static_cast<std::size_t>(curve[q]) * stride + j0;
        const __m256d fu = _mm256_set1_pd(fup[q]), fl = _mm256_set1_pd(flo[q]);
        u0 = _mm256_max_pd(u0, _mm256_min_pd(fu, _mm256_loadu_pd(SU + off)));
        u1 = _mm256_max_pd(u1, _mm256_min_pd(fu, _mm256_loadu_pd(SU + off + 4)));
        l0 = _mm256_max_pd(l0, _mm256_min_pd(fl, _mm256_loadu_pd(SL + off)));
        l1 = _mm256_max_pd(l1, _mm256_min_pd(fl, _mm256_loadu_pd(SL + off + 4)));
      }
    }
    _mm256_storeu_pd(AU + j0, u0);
    _mm256_storeu_pd(AU + j0 + 4, u1);
    _mm256_storeu_pd(AL + j0, l0);
    _mm256_storeu_pd(AL + j0 + 4, l1);
    const __m256d y0 = _mm256_loadu_pd(Y + j0), y1 = _mm256_loadu_pd(Y + j0 + 4);
    // No FMA: the products are rounded like the baseline kernel's.
    const __m256d A = _mm256_add_pd(_mm256_mul_pd(y0, l0), _mm256_mul_pd(y1, l1));
    const __m256d B = _mm256_add_pd(l0, l1);
    const __m256d C = _mm256_add_pd(_mm256_mul_pd(y0, u0), _mm256_mul_pd(y1, u1));
    const __m256d D = _mm256_add_pd(u0, u1);
    const __m256d h1 = _mm256_hadd_pd(A, B), h2 = _mm256_hadd_pd(C, D);  // [A01 B01 A23 B23]
    const __m256d lo = _mm256_permute2f128_pd(h1, h2, 0x20);              // [A01 B01 C01 D01]
    const __m256d hi = _mm256_permute2f128_pd(h1, h2, 0x31);              // [A23 B23 C23 D23]
    const __m256d s = _mm256_add_pd(lo, hi);
    _mm256_storeu_pd(bs + 4 * (j0 / 8), s);
    t = _mm256_add_pd(t, s);
  }
  double r[4];
  _mm256_storeu_pd(r, t);
  return Sums{r[0], r[1], r[2], r[3]};
}
}  // namespace

Sums aggregate_max_min_baseline(const AggregateArgs& a) {
  return dispatch_items(a.items, [&](auto n) { return max_min_baseline<decltype(n)::value>(a); });
}

Sums aggregate_max_min_avx2(const AggregateArgs& a) {
  return dispatch_items(a.items, [&](auto n) { return max_min_avx2<decltype(n)::value>(a); });
}

Sums aggregate_max_min(const AggregateArgs& a) {
  return core::cpu_has_avx2() ? aggregate_max_min_avx2(a) : aggregate_max_min_baseline(a);
}
#else
Sums aggregate_max_min_baseline(const AggregateArgs&) { return {}; }
Sums aggregate_max_min_avx2(const AggregateArgs&) { return {}; }
Sums aggregate_max_min(const AggregateArgs&) { return {}; }
#endif

}  // namespace iaofc::fuzzy::detail
