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

namespace {
// Sums over all points: sum x L, sum L, sum x U, sum U.
struct Totals {
  double xl = 0.0, l = 0.0, xu = 0.0, u = 0.0;
};
inline Totals totals(const double* x, const double* L, const double* U, std::size_t n) {
  Totals t;
  for (std::size_t i = 0; i < n; ++i) {
    t.xl += x[i] * L[i];
    t.l += L[i];
    t.xu += x[i] * U[i];
    t.u += U[i];
  }
  return t;
}

// The KM fixed-point iteration from switch point k, given the sums a/b of the weights for
// that k; moves the sums incrementally between successive switch points.
// left: the first k points take U (y_l); otherwise the first k take L (y_r).
double km_iterate(const double* x, const double* L, const double* U, std::size_t n, std::size_t k,
                  double a, double b, bool left) {
  const double s = left ? 1.0 : -1.0;  // moving a point into the head adds U - L for y_l
  double y = a / b;
  for (std::size_t it = 0; it <= n; ++it) {
    const std::size_t k2 = switch_index(x, n, y);
    if (k2 == k) break;
    double da = 0.0, db = 0.0;
    if (k2 > k) {
      for (std::size_t i = k; i < k2; ++i) { da += x[i] * (U[i] - L[i]); db += U[i] - L[i]; }
    } else {
      for (std::size_t i = k2; i < k; ++i) { da -= x[i] * (U[i] - L[i]); db -= U[i] - L[i]; }
    }
    a += s * da;
    b += s * db;
    k = k2;
    y = a / b;
  }
  return y;
}

// Both ends from one start k: head sums of (U - L) serve y_l (+) and y_r (-).
Interval km_from(const double* x, const double* L, const double* U, std::size_t n, const Totals& t,
                 std::size_t k_left, std::size_t k_right) {
  auto head = [&](std::size_t k, double& da, double& db) {
    da = db = 0.0;
    for (std::size_t i = 0; i < k; ++i) { da += x[i] * (U[i] - L[i]); db += U[i] - L[i]; }
  };
  double dal, dbl, dar, dbr;
  head(k_left, dal, dbl);
  if (k_right == k_left) {
    dar = dal;
    dbr = dbl;
  } else {
    head(k_right, dar, dbr);
  }
  return {km_iterate(x, L, U, n, k_left, t.xl + dal, t.l + dbl, true),
          km_iterate(x, L, U, n, k_right, t.xu - dar, t.u - dbr, false)};
}
}  // namespace

// Karnik-Mendel: start from the mean weights, move the switch point to the current
// centroid and recompute until it stops moving (finite, at most n steps).
Interval reduce_karnik_mendel(const double* x, const double* L, const double* U, std::size_t n) {
  if (n == 1) return {x[0], x[0]};
  const Totals t = totals(x, L, U, n);
  const std::size_t k0 = switch_index(x, n, (t.xl + t.xu) / (t.l + t.u));
  return km_from(x, L, U, n, t, k0, k0);
}

// Enhanced KM (Wu & Mendel 2009): the same iteration with incremental sums, started at
// k = round(n / 2.4) for y_l and round(n / 1.7) for y_r.
Interval reduce_ekm(const double* x, const double* L, const double* U, std::size_t n) {
  if (n == 1) return {x[0], x[0]};
  auto start = [n](double div) {
    return std::clamp<std::size_t>(static_cast<std::size_t>(std::lround(static_cast<double>(n) / div)), 1,
                                   n - 1);
  };
  return km_from(x, L, U, n, totals(x, L, U, n), start(2.4), start(1.7));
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
