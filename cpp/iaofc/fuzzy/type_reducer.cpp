#include "iaofc/fuzzy/type_reducer.hpp"

#include <algorithm>
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#include <cmath>
#include <limits>
#include <stdexcept>

namespace iaofc::fuzzy {

namespace {
struct MethodName {
  TypeReduction method;
  const char* name;
};
constexpr MethodName kMethods[] = {
    {TypeReduction::KarnikMendel, "karnikmendel"}, {TypeReduction::EKM, "ekm"},
    {TypeReduction::IASC, "iasc"},                 {TypeReduction::EIASC, "eiasc"},
    {TypeReduction::Exact, "exact"},               {TypeReduction::NieTan, "nietan"},
};


// Switch index k: largest k in [1, n-1] with x[k-1] <= c (the first k points lie at or
// left of c). Found from an interpolated guess, corrected by stepping: exact for any sorted
// x, and one or two steps on the uniform output grid (a binary search costs more here).
inline std::size_t switch_index(const double* x, std::size_t n, double c) {
  std::size_t k;
  if (!(c >= x[0])) {  // also NaN
    k = 0;
  } else if (c >= x[n - 1]) {
    k = n;
  } else {
    const double g = (c - x[0]) / (x[n - 1] - x[0]) * static_cast<double>(n - 1);
    k = std::min<std::size_t>(static_cast<std::size_t>(g) + 1, n - 1);
    while (k < n && x[k] <= c) ++k;
    while (k > 0 && x[k - 1] > c) --k;
  }
  return std::clamp<std::size_t>(k, 1, n - 1);
}

// Sums of x U, U, x L, L over a range of points.
struct Part {
  double xu = 0.0, u = 0.0, xl = 0.0, l = 0.0;
  void add(const double* x, const double* L, const double* U, std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      xu += x[i] * U[i];
      u += U[i];
      xl += x[i] * L[i];
      l += L[i];
    }
  }
  static Part of(const double* x, const double* L, const double* U, std::size_t b, std::size_t e) {
    Part p;
    p.add(x, L, U, b, e);
    return p;
  }
};

Sums sums_of(const double* x, const double* L, const double* U, std::size_t n) {
  const Part p = Part::of(x, L, U, 0, n);
  return Sums{p.xl, p.l, p.xu, p.u};
}

// y_l at switch k from the prefix [0, k) (takes U; the rest takes L).
inline double left_value(const Part& prefix, const Sums& t) {
  return (prefix.xu + (t.xl - prefix.xl)) / (prefix.u + (t.l - prefix.l));
}
// y_r at switch k from the suffix [k, n) (takes U; the head takes L).
inline double right_value(const Part& suffix, const Sums& t) {
  return ((t.xl - suffix.xl) + suffix.xu) / ((t.l - suffix.l) + suffix.u);
}

// The KM fixed-point iteration for y_l from switch point k. A growing prefix is extended,
// a shrinking one recomputed (it is then the smaller side), so no sum loses precision.
double km_left(const double* x, const double* L, const double* U, std::size_t n, std::size_t k,
               const Sums& t) {
  Part pre = Part::of(x, L, U, 0, k);
  double y = left_value(pre, t);
  for (std::size_t it = 0; it <= n; ++it) {
    const std::size_t k2 = switch_index(x, n, y);
    if (k2 == k) break;
    if (k2 > k) pre.add(x, L, U, k, k2);
    else pre = Part::of(x, L, U, 0, k2);
    k = k2;
    y = left_value(pre, t);
  }
  return y;
}

double km_right(const double* x, const double* L, const double* U, std::size_t n, std::size_t k,
                const Sums& t) {
  Part suf = Part::of(x, L, U, k, n);
  double y = right_value(suf, t);
  for (std::size_t it = 0; it <= n; ++it) {
    const std::size_t k2 = switch_index(x, n, y);
    if (k2 == k) break;
    if (k2 < k) suf.add(x, L, U, k2, k);
    else suf = Part::of(x, L, U, k2, n);
    k = k2;
    y = right_value(suf, t);
  }
  return y;
}

Interval karnik_mendel(const double* x, const double* L, const double* U, std::size_t n, const Sums& t) {
  if (n == 1) return {x[0], x[0]};
  // Start at the centroid of the mean weights (L + U) / 2.
  const std::size_t k0 = switch_index(x, n, (t.xl + t.xu) / (t.l + t.u));
  return {km_left(x, L, U, n, k0, t), km_right(x, L, U, n, k0, t)};
}

Interval ekm(const double* x, const double* L, const double* U, std::size_t n, const Sums& t) {
  if (n == 1) return {x[0], x[0]};
  auto start = [n](double div) {
    return std::clamp<std::size_t>(static_cast<std::size_t>(std::lround(static_cast<double>(n) / div)), 1,
                                   n - 1);
  };
  return {km_left(x, L, U, n, start(2.4), t), km_right(x, L, U, n, start(1.7), t)};
}

// Left end, searched upward from "all L": giving point i its upper weight lowers the
// average exactly when x_i lies below it, and once x_i >= average no later point can.
double iasc_left(const double* x, const double* L, const double* U, std::size_t n, const Sums& t) {
  Part pre;
  double y = t.l > 0.0 ? t.xl / t.l : std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    if (x[i] >= y) break;
    pre.add(x, L, U, i, i + 1);
    y = left_value(pre, t);
  }
  return y;
}

Interval iasc(const double* x, const double* L, const double* U, std::size_t n, const Sums& t) {
  // Right end, also from the left: from "all U" give point i its lower weight while that
  // raises the average. The walk decides with running sums; the result at the stopping
  // point is recomputed from its own (smaller) suffix.
  double a = t.xu, b = t.u;
  std::size_t k = 0;
  for (; k + 1 < n; ++k) {
    const double d = U[k] - L[k];
    if (x[k] >= a / b || !(b - d > 0.0)) break;
    a -= x[k] * d;
    b -= d;
  }
  return {iasc_left(x, L, U, n, t), right_value(Part::of(x, L, U, k, n), t)};
}

Interval eiasc(const double* x, const double* L, const double* U, std::size_t n, const Sums& t) {
  // Right end searched from the right: the suffix taking U grows while x_i > average.
  Part suf;
  double y = t.l > 0.0 ? t.xl / t.l : -std::numeric_limits<double>::infinity();
  for (std::size_t i = n; i-- > 0;) {
    if (x[i] <= y) break;
    suf.add(x, L, U, i, i + 1);
    y = right_value(suf, t);
  }
  return {iasc_left(x, L, U, n, t), y};
}

// Exact: the optimum is at a switch point, so score every k = 0..n: y_l with a growing
// prefix, y_r with a growing suffix.
Interval exact(const double* x, const double* L, const double* U, std::size_t n, const Sums& t) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  double lo = t.l > 0.0 ? t.xl / t.l : inf;  // k = 0: all L
  double hi = t.l > 0.0 ? t.xl / t.l : -inf;  // k = n: all L
  Part pre, suf;
  for (std::size_t k = 0, j = n - 1; k < n; ++k, --j) {
    pre.xu += x[k] * U[k]; pre.u += U[k]; pre.xl += x[k] * L[k]; pre.l += L[k];
    suf.xu += x[j] * U[j]; suf.u += U[j]; suf.xl += x[j] * L[j]; suf.l += L[j];
    lo = std::min(lo, left_value(pre, t));
    hi = std::max(hi, right_value(suf, t));
  }
  return {lo, hi};
}

Interval nie_tan(const Sums& t) {
  const double y = (t.xl + t.xu) / (t.l + t.u);
  return {y, y};
}
}  // namespace

const char* type_reduction_name(TypeReduction method) {
  for (const auto& m : kMethods)
    if (m.method == method) return m.name;
  return "?";
}

TypeReduction parse_type_reduction(const std::string& name) {
  for (const auto& m : kMethods)
    if (name == m.name) return m.method;
  throw std::invalid_argument("unknown type-reduction method '" + name +
                              "' (expected karnikmendel, ekm, iasc, eiasc, exact, nietan)");
}

// Karnik-Mendel (2001): start from the mean weights, move the switch point to the current
// centroid and recompute until it stops moving (finite, at most n steps).
Interval reduce_karnik_mendel(const double* x, const double* L, const double* U, std::size_t n) {
  return karnik_mendel(x, L, U, n, sums_of(x, L, U, n));
}
// Enhanced KM (Wu & Mendel 2009): the same iteration started at k = round(n / 2.4) for y_l
// and round(n / 1.7) for y_r, with sums updated only between the old and the new k.
Interval reduce_ekm(const double* x, const double* L, const double* U, std::size_t n) {
  return ekm(x, L, U, n, sums_of(x, L, U, n));
}
// IASC (Duran, Bernal & Melgarejo 2008): both ends searched incrementally from the left.
Interval reduce_iasc(const double* x, const double* L, const double* U, std::size_t n) {
  return iasc(x, L, U, n, sums_of(x, L, U, n));
}
// EIASC (Wu & Nie 2011): y_l from the left end, y_r from the right end.
Interval reduce_eiasc(const double* x, const double* L, const double* U, std::size_t n) {
  return eiasc(x, L, U, n, sums_of(x, L, U, n));
}
Interval reduce_exact(const double* x, const double* L, const double* U, std::size_t n) {
  return exact(x, L, U, n, sums_of(x, L, U, n));
}
Interval reduce_nie_tan(const double* x, const double* L, const double* U, std::size_t n) {
  return nie_tan(sums_of(x, L, U, n));
}

Reduction type_reduce(TypeReduction method, const double* x, const double* L, const double* U,
                      std::size_t n, const Sums& sums) {
  Reduction r;
  std::size_t first = 0, last = n;
  while (first < n && !(U[first] > 0.0)) ++first;
  while (last > first && !(U[last - 1] > 0.0)) --last;
  if (first == last) {
    r.empty = true;
    return r;
  }
  // Trimmed points have U = 0 and so L = 0: the totals are unchanged.
  x += first; L += first; U += first;
  const std::size_t m = last - first;
  if (!(sums.l > 0.0) && method != TypeReduction::NieTan) {
    r.y = {x[0], x[m - 1]};  // no lower weight: the ends of the upper support
    return r;
  }
  switch (method) {
    case TypeReduction::KarnikMendel: r.y = karnik_mendel(x, L, U, m, sums); break;
    case TypeReduction::EKM: r.y = ekm(x, L, U, m, sums); break;
    case TypeReduction::IASC: r.y = iasc(x, L, U, m, sums); break;
    case TypeReduction::EIASC: r.y = eiasc(x, L, U, m, sums); break;
    case TypeReduction::Exact: r.y = exact(x, L, U, m, sums); break;
    case TypeReduction::NieTan: r.y = nie_tan(sums); break;
  }
  return r;
}

Reduction type_reduce(TypeReduction method, const double* x, const double* L, const double* U,
                      std::size_t n) {
  return type_reduce(method, x, L, U, n, sums_of(x, L, U, n));
}

namespace {
// KM's switch point without iterating. For y_l let the first k points take U and the rest
// L; the centroid f(k) = N(k) / D(k) moves towards x_k when point k switches, so the test
// x_k D(k) < N(k) holds up to the optimum k* and fails from there on, and f(k*) is the
// minimum KM converges to (x_{k*-1} <= f(k*) <= x_{k*}). It is tested first at block starts
// from the block totals, then point by point inside one block. y_r is the mirror image,
// searched from the right. As in the generic reducers, y_l uses prefix sums and totals
// minus prefixes of L only (its D >= sum L, so nothing cancels); y_r suffix sums.
// Needs sum L > 0 (then every D > 0).
#ifdef __SSE2__
// The sums kept as pairs (x U, U) and (x L, L): each lane takes the same additions as the
// scalar form below, in the same order ((x, 1) * U is (x U, U) exactly), two at a time.
inline __m128d num_den(__m128d pu, __m128d pl, __m128d tl) { return _mm_add_pd(pu, _mm_sub_pd(tl, pl)); }
inline double hi(__m128d v) { return _mm_cvtsd_f64(_mm_unpackhi_pd(v, v)); }

double switch_left(const double* x, const double* L, const double* U, std::size_t n,
                   const double* bs, std::size_t nb, std::size_t B, const Sums& t) {
  const __m128d tl = _mm_set_pd(t.l, t.xl);
  __m128d pu = _mm_setzero_pd(), pl = pu;  // (sum x U, sum U), (sum x L, sum L) over points < k
  std::size_t b = 1;
  for (; b < nb; ++b) {
    const double* s = bs + 4 * (b - 1);
    const __m128d qu = _mm_add_pd(pu, _mm_loadu_pd(s + 2)), ql = _mm_add_pd(pl, _mm_loadu_pd(s));
    const __m128d nd = num_den(qu, ql, tl);
    if (!(x[b * B] * hi(nd) < _mm_cvtsd_f64(nd))) break;
    pu = qu;
    pl = ql;
  }
  const std::size_t k1 = std::min(b * B, n);
  for (std::size_t k = (b - 1) * B; k < k1; ++k) {
    const __m128d x1 = _mm_unpacklo_pd(_mm_load_sd(x + k), _mm_set_sd(1.0));
    pu = _mm_add_pd(pu, _mm_mul_pd(x1, _mm_set1_pd(U[k])));
    pl = _mm_add_pd(pl, _mm_mul_pd(x1, _mm_set1_pd(L[k])));
    const __m128d nd = num_den(pu, pl, tl);
    const double num = _mm_cvtsd_f64(nd), den = hi(nd);
    if (k + 1 == k1 || !(x[k + 1] * den < num)) return num / den;
  }
  return x[0];  // not reached: the block has at least one point
}

double switch_right(const double* x, const double* L, const double* U, std::size_t n,
                    const double* bs, std::size_t nb, std::size_t B, const Sums& t) {
  const __m128d tl = _mm_set_pd(t.l, t.xl);
  __m128d su = _mm_setzero_pd(), sl = su;  // over points >= k
  std::size_t b = nb - 1;
  for (; b > 0; --b) {
    const double* s = bs + 4 * b;
    const __m128d qu = _mm_add_pd(su, _mm_loadu_pd(s + 2)), ql = _mm_add_pd(sl, _mm_loadu_pd(s));
    const __m128d nd = num_den(qu, ql, tl);
    if (!(x[b * B - 1] * hi(nd) > _mm_cvtsd_f64(nd))) break;
    su = qu;
    sl = ql;
  }
  const std::size_t k0 = b * B;
  for (std::size_t k = std::min(k0 + B, n); k-- > k0;) {
    const __m128d x1 = _mm_unpacklo_pd(_mm_load_sd(x + k), _mm_set_sd(1.0));
    su = _mm_add_pd(su, _mm_mul_pd(x1, _mm_set1_pd(U[k])));
    sl = _mm_add_pd(sl, _mm_mul_pd(x1, _mm_set1_pd(L[k])));
    const __m128d nd = num_den(su, sl, tl);
    const double num = _mm_cvtsd_f64(nd), den = hi(nd);
    if (k == k0 || !(x[k - 1] * den > num)) return num / den;
  }
  return x[n - 1];  // not reached
}
#else
double switch_left(const double* x, const double* L, const double* U, std::size_t n,
                   const double* bs, std::size_t nb, std::size_t B, const Sums& t) {
  double pxu = 0.0, pu = 0.0, pxl = 0.0, pl = 0.0;  // sums over points < k
  std::size_t b = 1;
  for (; b < nb; ++b) {
    const double* s = bs + 4 * (b - 1);
    const double qxu = pxu + s[2], qu = pu + s[3], qxl = pxl + s[0], ql = pl + s[1];
    if (!(x[b * B] * (qu + (t.l - ql)) < qxu + (t.xl - qxl))) break;
    pxu = qxu; pu = qu; pxl = qxl; pl = ql;
  }
  const std::size_t k1 = std::min(b * B, n);
  for (std::size_t k = (b - 1) * B; k < k1; ++k) {
    pxu += x[k] * U[k]; pu += U[k]; pxl += x[k] * L[k]; pl += L[k];
    const double num = pxu + (t.xl - pxl), den = pu + (t.l - pl);
    if (k + 1 == k1 || !(x[k + 1] * den < num)) return num / den;
  }
  return x[0];  // not reached: the block has at least one point
}

// y_r: the last n - k points take U, the rest L; scanning k downwards from n, the test
// x_{k-1} D(k) > N(k) holds down to the optimum.
double switch_right(const double* x, const double* L, const double* U, std::size_t n,
                    const double* bs, std::size_t nb, std::size_t B, const Sums& t) {
  double sxu = 0.0, su = 0.0, sxl = 0.0, sl = 0.0;  // sums over points >= k
  std::size_t b = nb - 1;  // candidate k = b * B (block starts), from the right
  for (; b > 0; --b) {
    const double* s = bs + 4 * b;
    const double qxu = sxu + s[2], qu = su + s[3], qxl = sxl + s[0], ql = sl + s[1];
    if (!(x[b * B - 1] * (qu + (t.l - ql)) > qxu + (t.xl - qxl))) break;
    sxu = qxu; su = qu; sxl = qxl; sl = ql;
  }
  // Points [b B, (b + 1) B) are not in the suffix yet; add them one at a time from the right.
  const std::size_t k0 = b * B;
  for (std::size_t k = std::min(k0 + B, n); k-- > k0;) {
    sxu += x[k] * U[k]; su += U[k]; sxl += x[k] * L[k]; sl += L[k];
    const double num = sxu + (t.xl - sxl), den = su + (t.l - sl);
    if (k == k0 || !(x[k - 1] * den > num)) return num / den;
  }
  return x[n - 1];  // not reached
}
#endif
}  // namespace

Interval reduce_karnik_mendel_blocks(const double* x, const double* L, const double* U, std::size_t n,
                                     const double* block_sums, std::size_t num_blocks, std::size_t block,
                                     const Sums& totals) {
  return {switch_left(x, L, U, n, block_sums, num_blocks, block, totals),
          switch_right(x, L, U, n, block_sums, num_blocks, block, totals)};
}

}  // namespace iaofc::fuzzy
