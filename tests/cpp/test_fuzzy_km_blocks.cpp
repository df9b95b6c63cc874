// reduce_karnik_mendel_blocks (FuzzySystem's KM fast path) against the iterative KM reducer
// and, for small sets, brute force over the vertices {L_i, U_i}^n.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "iaofc/fuzzy/type_reducer.hpp"

using namespace iaofc::fuzzy;

namespace {
struct Blocked {
  std::vector<double> x, L, U, bs;
  Sums totals;
  std::size_t nb;
};
// x sorted, the weights zero padded to whole blocks, per-block and total sums.
Blocked make(std::size_t n, std::size_t block, std::mt19937& rng, double zero_lower_share) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Blocked b;
  b.nb = (n + block - 1) / block;
  b.x.assign(b.nb * block, 0.0);
  b.L.assign(b.nb * block, 0.0);
  b.U.assign(b.nb * block, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    b.x[i] = -1.0 + 2.0 * static_cast<double>(i) / static_cast<double>(n - 1);
    b.U[i] = 0.05 + 0.95 * u01(rng);
    b.L[i] = u01(rng) < zero_lower_share ? 0.0 : b.U[i] * u01(rng);
  }
  b.L[n / 2] = 0.5 * b.U[n / 2];  // sum L > 0
  for (std::size_t i = n; i < b.x.size(); ++i) b.x[i] = b.x[n - 1];
  b.bs.assign(4 * b.nb, 0.0);
  for (std::size_t i = 0; i < b.x.size(); ++i) {
    double* s = &b.bs[4 * (i / block)];
    s[0] += b.x[i] * b.L[i];
    s[1] += b.L[i];
    s[2] += b.x[i] * b.U[i];
    s[3] += b.U[i];
  }
  for (std::size_t k = 0; k < b.nb; ++k) {
    b.totals.xl += b.bs[4 * k];
    b.totals.l += b.bs[4 * k + 1];
    b.totals.xu += b.bs[4 * k + 2];
    b.totals.u += b.bs[4 * k + 3];
  }
  return b;
}
}  // namespace

TEST_CASE("reduce_karnik_mendel_blocks: the interval of iterative KM, for any set size and block") {
  std::mt19937 rng(20261216);
  for (std::size_t block : {std::size_t{1}, std::size_t{4}, std::size_t{8}})
    for (std::size_t n : {std::size_t{2}, std::size_t{7}, std::size_t{8}, std::size_t{9}, std::size_t{101}})
      for (double zero_share : {0.0, 0.5, 0.9})
        for (int rep = 0; rep < 20; ++rep) {
          const Blocked b = make(n, block, rng, zero_share);
          const Interval fast =
              reduce_karnik_mendel_blocks(b.x.data(), b.L.data(), b.U.data(), n, b.bs.data(), b.nb, block, b.totals);
          const Interval km = reduce_karnik_mendel(b.x.data(), b.L.data(), b.U.data(), n);
          CAPTURE(n);
          CAPTURE(block);
          CHECK(fast.lower == doctest::Approx(km.lower).epsilon(1e-12));
          CHECK(fast.upper == doctest::Approx(km.upper).epsilon(1e-12));
          if (n <= 9) {  // brute force over the 2^n vertices
            double lo = INFINITY, hi = -INFINITY;
            for (unsigned mask = 0; mask < (1u << n); ++mask) {
              double a = 0, d = 0;
              for (std::size_t i = 0; i < n; ++i) {
                const double t = (mask >> i & 1u) ? b.U[i] : b.L[i];
                a += b.x[i] * t;
                d += t;
              }
              lo = std::min(lo, a / d);
              hi = std::max(hi, a / d);
            }
            CHECK(fast.lower == doctest::Approx(lo).epsilon(1e-12));
            CHECK(fast.upper == doctest::Approx(hi).epsilon(1e-12));
          }
        }
}
