#include "iaofc/fuzzy/type_reducer.hpp"

#include <algorithm>
#include <cmath>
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

// Switch index k (0-based count of leading points): largest k in [1, n-1] with
// x[k-1] <= c, i.e. the first k points lie at or left of c.
inline std::size_t switch_index(const double* x, std::size_t n, double c) {
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(x, x + n, c) - x);
  return std::clamp<std::size_t>(k, 1, n - 1);
}

// y_l(k): first k points take U, the rest L. y_r(k): first k take L, the rest U.
inline double centroid_left(const double* x, const double* L, const double* U, std::size_t n,
                            std::size_t k) {
  double a = 0.0, b = 0.0;
  for (std::size_t i = 0; i < k; ++i) { a += x[i] * U[i]; b += U[i]; }
  for (std::size_t i = k; i < n; ++i) { a += x[i] * L[i]; b += L[i]; }
  return a / b;
}
inline double centroid_right(const double* x, const double* L, const double* U, std::size_t n,
                             std::size_t k) {
  double a = 0.0, b = 0.0;
  for (std::size_t i = 0; i < k; ++i) { a += x[i] * L[i]; b += L[i]; }
  for (std::size_t i = k; i < n; ++i) { a += x[i] * U[i]; b += U[i]; }
  return a / b;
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

// Karnik-Mendel: start from the mean weights, move the switch point to the current
// centroid and recompute until it stops moving (finite, at most n steps).
Interval reduce_karnik_mendel(const double* x, const double* L, const double* U, std::size_t n) {
  if (n == 1) return {x[0], x[0]};
  double a = 0.0, b = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 0.5 * (L[i] + U[i]);
    a += x[i] * t;
    b += t;
  }
  const double c0 = a / b;
  Interval out{};
  {
    std::size_t k = switch_index(x, n, c0);
    double y = centroid_left(x, L, U, n, k);
    for (std::size_t it = 0; it <= n; ++it) {
      const std::size_t k2 = switch_index(x, n, y);
      if (k2 == k) break;
      k = k2;
      y = centroid_left(x, L, U, n, k);
    }
    out.lower = y;
  }
  {
    std::size_t k = switch_index(x, n, c0);
    double y = centroid_right(x, L, U, n, k);
    for (std::size_t it = 0; it <= n; ++it) {
      const std::size_t k2 = switch_index(x, n, y);
      if (k2 == k) break;
      k = k2;
      y = centroid_right(x, L, U, n, k);
    }
    out.upper = y;
  }
  return out;
}

// Enhanced KM (Wu & Mendel 2009): better start, then incremental sums over only the
// indices between the old and the new switch point.
Interval reduce_ekm(const double* x, const double* L, const double* U, std::size_t n) {
  if (n == 1) return {x[0], x[0]};
  Interval out{};
  {
    std::size_t k = std::clamp<std::size_t>(
        static_cast<std::size_t>(std::lround(static_cast<double>(n) / 2.4)), 1, n - 1);
    double a = 0.0, b = 0.0;
    for (std::size_t i = 0; i < k; ++i) { a += x[i] * U[i]; b += U[i]; }
    for (std::size_t i = k; i < n; ++i) { a += x[i] * L[i]; b += L[i]; }
    double y = a / b;
    for (std::size_t it = 0; it <= n; ++it) {
      const std::size_t k2 = switch_index(x, n, y);
      if (k2 == k) break;
      // Points [k, k2) move from L to U when k2 > k; [k2, k) move from U to L otherwise.
      if (k2 > k) {
        for (std::size_t i = k; i < k2; ++i) { a += x[i] * (U[i] - L[i]); b += U[i] - L[i]; }
      } else {
        for (std::size_t i = k2; i < k; ++i) { a -= x[i] * (U[i] - L[i]); b -= U[i] - L[i]; }
      }
      k = k2;
      y = a / b;
    }
    out.lower = y;
  }
  {
    std::size_t k = std::clamp<std::size_t>(
        static_cast<std::size_t>(std::lround(static_cast<double>(n) / 1.7)), 1, n - 1);
    double a = 0.0, b = 0.0;
    for (std::size_t i = 0; i < k; ++i) { a += x[i] * L[i]; b += L[i]; }
    for (std::size_t i = k; i < n; ++i) { a += x[i] * U[i]; b += U[i]; }
    double y = a / b;
    for (std::size_t it = 0; it <= n; ++it) {
      const std::size_t k2 = switch_index(x, n, y);
      if (k2 == k) break;
      if (k2 > k) {
        for (std::size_t i = k; i < k2; ++i) { a -= x[i] * (U[i] - L[i]); b -= U[i] - L[i]; }
      } else {
        for (std::size_t i = k2; i < k; ++i) { a += x[i] * (U[i] - L[i]); b += U[i] - L[i]; }
      }
      k = k2;
      y = a / b;
    }
    out.upper = y;
  }
  return out;
}

namespace {
// Left end, searched upward from "all L": giving point i its upper weight lowers the
// average exactly when x_i lies below it, and once x_i >= average no later point can.
double iasc_left_from_start(const double* x, const double* L, const double* U, std::size_t n) {
  double a = 0.0, b = 0.0;
  for (std::size_t i = 0; i < n; ++i) { a += x[i] * L[i]; b += L[i]; }
  for (std::size_t i = 0; i < n; ++i) {
    if (b > 0.0 && x[i] >= a / b) break;
    a += x[i] * (U[i] - L[i]);
    b += U[i] - L[i];
  }
  return a / b;
}
}  // namespace

// IASC (Duran, Bernal & Melgarejo 2008): both ends searched from the left end.
Interval reduce_iasc(const double* x, const double* L, const double* U, std::size_t n) {
  Interval out{};
  out.lower = iasc_left_from_start(x, L, U, n);
  // Right end: from "all U", give point i its lower weight while that raises the average.
  double a = 0.0, b = 0.0;
  for (std::size_t i = 0; i < n; ++i) { a += x[i] * U[i]; b += U[i]; }
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double d = U[i] - L[i];
    if (x[i] >= a / b || b - d <= 0.0) break;
    a -= x[i] * d;
    b -= d;
  }
  out.upper = a / b;
  return out;
}

// EIASC (Wu & Nie 2011): the right end is searched from the right end instead.
Interval reduce_eiasc(const double* x, const double* L, const double* U, std::size_t n) {
  Interval out{};
  out.lower = iasc_left_from_start(x, L, U, n);
  double a = 0.0, b = 0.0;
  for (std::size_t i = 0; i < n; ++i) { a += x[i] * L[i]; b += L[i]; }
  for (std::size_t i = n; i-- > 0;) {
    if (b > 0.0 && x[i] <= a / b) break;
    a += x[i] * (U[i] - L[i]);
    b += U[i] - L[i];
  }
  out.upper = a / b;
  return out;
}

// Exact: the optimum is at a switch point, so score every k = 0..n with running sums.
Interval reduce_exact(const double* x, const double* L, const double* U, std::size_t n) {
  double aL = 0.0, bL = 0.0, aU = 0.0, bU = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    aL += x[i] * L[i]; bL += L[i];
    aU += x[i] * U[i]; bU += U[i];
  }
  // k = 0: y_l candidate all L, y_r candidate all U.
  double lo = bL > 0.0 ? aL / bL : std::numeric_limits<double>::infinity();
  double hi = bU > 0.0 ? aU / bU : -std::numeric_limits<double>::infinity();
  double al = aL, bl = bL, ar = aU, br = bU;
  for (std::size_t k = 0; k < n; ++k) {
    const double d = U[k] - L[k];
    al += x[k] * d; bl += d;  // first k+1 points take U
    ar -= x[k] * d; br -= d;  // first k+1 points take L
    if (bl > 0.0) lo = std::min(lo, al / bl);
    if (br > 0.0) hi = std::max(hi, ar / br);
  }
  return {lo, hi};
}

Interval reduce_nie_tan(const double* x, const double* L, const double* U, std::size_t n) {
  double a = 0.0, b = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = L[i] + U[i];
    a += x[i] * t;
    b += t;
  }
  const double y = a / b;
  return {y, y};
}

Reduction type_reduce(TypeReduction method, const double* x, const double* L, const double* U,
                      std::size_t n) {
  Reduction r;
  std::size_t first = 0, last = n;
  while (first < n && !(U[first] > 0.0)) ++first;
  while (last > first && !(U[last - 1] > 0.0)) --last;
  if (first == last) {
    r.empty = true;
    return r;
  }
  x += first; L += first; U += first;
  const std::size_t m = last - first;
  bool any_lower = false;
  for (std::size_t i = 0; i < m && !any_lower; ++i) any_lower = L[i] > 0.0;
  if (!any_lower && method != TypeReduction::NieTan) {
    r.y = {x[0], x[m - 1]};
    return r;
  }
  switch (method) {
    case TypeReduction::KarnikMendel: r.y = reduce_karnik_mendel(x, L, U, m); break;
    case TypeReduction::EKM: r.y = reduce_ekm(x, L, U, m); break;
    case TypeReduction::IASC: r.y = reduce_iasc(x, L, U, m); break;
    case TypeReduction::EIASC: r.y = reduce_eiasc(x, L, U, m); break;
    case TypeReduction::Exact: r.y = reduce_exact(x, L, U, m); break;
    case TypeReduction::NieTan: r.y = reduce_nie_tan(x, L, U, m); break;
  }
  return r;
}

}  // namespace iaofc::fuzzy
