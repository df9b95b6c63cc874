// Type reduction: all exact methods agree with each other and with brute force.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "iaofc/fuzzy/type_reducer.hpp"

using namespace iaofc::fuzzy;

namespace {
// Brute force over every theta in {L_i, U_i}^n (the extremes are at vertices).
Interval brute(const std::vector<double>& x, const std::vector<double>& L, const std::vector<double>& U) {
  const std::size_t n = x.size();
  Interval r{INFINITY, -INFINITY};
  for (unsigned mask = 0; mask < (1u << n); ++mask) {
    double a = 0, b = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double t = (mask >> i & 1u) ? U[i] : L[i];
      a += x[i] * t;
      b += t;
    }
    if (b > 0) {
      r.lower = std::min(r.lower, a / b);
      r.upper = std::max(r.upper, a / b);
    }
  }
  return r;
}

struct Fou {
  std::vector<double> x, L, U;
};

Fou random_fou(std::mt19937_64& rng, std::size_t n, bool zero_ends) {
  std::uniform_real_distribution<double> u01(0, 1);
  Fou f;
  double x = u01(rng) * 2 - 1;
  for (std::size_t i = 0; i < n; ++i) {
    x += u01(rng) < 0.1 ? 0.0 : u01(rng);  // occasional ties
    double hi = u01(rng), lo = hi * u01(rng);
    if (u01(rng) < 0.2) lo = 0;
    if (u01(rng) < 0.05) lo = hi;
    f.x.push_back(x);
    f.U.push_back(hi);
    f.L.push_back(lo);
  }
  if (zero_ends) {
    const std::size_t a = rng() % (n / 3 + 1), b = rng() % (n / 3 + 1);
    for (std::size_t i = 0; i < a; ++i) f.L[i] = f.U[i] = 0;
    for (std::size_t i = 0; i < b; ++i) f.L[n - 1 - i] = f.U[n - 1 - i] = 0;
  }
  return f;
}

constexpr TypeReduction kExact[] = {TypeReduction::KarnikMendel, TypeReduction::EKM,
                                    TypeReduction::IASC, TypeReduction::EIASC, TypeReduction::Exact};
}  // namespace

TEST_CASE("exact reducers equal brute force on small random footprints") {
  std::mt19937_64 rng(12345);
  for (int trial = 0; trial < 400; ++trial) {
    const std::size_t n = 1 + rng() % 12;
    Fou f = random_fou(rng, n, trial % 2 == 0);
    const Interval ref = brute(f.x, f.L, f.U);
    for (TypeReduction m : kExact) {
      const Reduction r = type_reduce(m, f.x.data(), f.L.data(), f.U.data(), n);
      if (!(ref.lower <= ref.upper)) {  // every U zero
        CHECK(r.empty);
        continue;
      }
      INFO("method " << type_reduction_name(m) << " n " << n << " trial " << trial);
      REQUIRE_FALSE(r.empty);
      CHECK(std::abs(r.y.lower - ref.lower) <= 1e-12);
      CHECK(std::abs(r.y.upper - ref.upper) <= 1e-12);
    }
  }
}

TEST_CASE("KM, EKM, IASC, EIASC and exact agree to 1e-12 on 101-point footprints") {
  std::mt19937_64 rng(777);
  for (int trial = 0; trial < 500; ++trial) {
    const std::size_t n = 2 + rng() % 200;
    Fou f = random_fou(rng, n, true);
    const Reduction ex = type_reduce(TypeReduction::Exact, f.x.data(), f.L.data(), f.U.data(), n);
    for (TypeReduction m : kExact) {
      const Reduction r = type_reduce(m, f.x.data(), f.L.data(), f.U.data(), n);
      INFO("method " << type_reduction_name(m) << " n " << n << " trial " << trial);
      CHECK(r.empty == ex.empty);
      if (ex.empty) continue;
      CHECK(std::abs(r.y.lower - ex.y.lower) <= 1e-12);
      CHECK(std::abs(r.y.upper - ex.y.upper) <= 1e-12);
      CHECK(r.y.lower <= r.y.upper + 1e-15);
    }
  }
}

TEST_CASE("tiny lower weights beside large upper ones stay exact") {
  // Long-double brute force as the reference; the double algorithms must not lose the
  // small denominators to cancellation against the large totals. (Not tested: upper
  // weights so small that two candidate switch points differ by less than the rounding of
  // the centroid; there only the exact method still separates them.)
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u01(0, 1);
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t n = 2 + rng() % 11;
    std::vector<double> x(n), L(n), U(n);
    const double lscale = std::pow(10.0, -static_cast<double>(rng() % 13));
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = static_cast<double>(i) / (n - 1);
      U[i] = u01(rng) < 0.2 ? 1e-3 * u01(rng) : u01(rng);
      L[i] = u01(rng) < 0.5 ? 0.0 : U[i] * lscale * u01(rng);
    }
    long double lo = INFINITY, hi = -INFINITY;
    for (unsigned mask = 0; mask < (1u << n); ++mask) {
      long double a = 0, b = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const long double t = (mask >> i & 1u) ? U[i] : L[i];
        a += x[i] * t;
        b += t;
      }
      if (b > 0) { lo = std::min(lo, a / b); hi = std::max(hi, a / b); }
    }
    for (TypeReduction m : kExact) {
      const Reduction r = type_reduce(m, x.data(), L.data(), U.data(), n);
      INFO("method " << std::string(type_reduction_name(m)) << " trial " << trial << " lscale " << lscale);
      CHECK(std::abs(r.y.lower - static_cast<double>(lo)) <= 1e-12);
      CHECK(std::abs(r.y.upper - static_cast<double>(hi)) <= 1e-12);
    }
  }
}

TEST_CASE("edge cases: all zero, lower all zero, type-1, single point, Nie-Tan") {
  std::vector<double> x{0, 1, 2, 3, 4}, Z(5, 0.0);
  CHECK(type_reduce(TypeReduction::KarnikMendel, x.data(), Z.data(), Z.data(), 5).empty);
  std::vector<double> U{0, 0.5, 1, 0.2, 0};
  for (TypeReduction m : kExact) {
    const Reduction r = type_reduce(m, x.data(), Z.data(), U.data(), 5);
    CHECK(r.y.lower == 1.0);  // smallest x with U > 0
    CHECK(r.y.upper == 3.0);  // largest
  }
  // L == U: the interval collapses to the type-1 centroid.
  const double c = (1 * 0.5 + 2 * 1 + 3 * 0.2) / 1.7;
  for (TypeReduction m : kExact) {
    const Reduction r = type_reduce(m, x.data(), U.data(), U.data(), 5);
    CHECK(r.y.lower == doctest::Approx(c).epsilon(1e-14));
    CHECK(r.y.upper == doctest::Approx(c).epsilon(1e-14));
  }
  std::vector<double> L{0, 0.25, 0.5, 0.1, 0};
  const Reduction nt = type_reduce(TypeReduction::NieTan, x.data(), L.data(), U.data(), 5);
  CHECK(nt.y.lower == doctest::Approx((1 * 0.75 + 2 * 1.5 + 3 * 0.3) / 2.55));
  CHECK(nt.y.lower == nt.y.upper);
  double one = 7, w = 0.3, lw = 0.1;
  CHECK(type_reduce(TypeReduction::EKM, &one, &lw, &w, 1).y.lower == 7);
  CHECK(parse_type_reduction("eiasc") == TypeReduction::EIASC);
  CHECK_THROWS_AS(parse_type_reduction("foo"), std::invalid_argument);
}
