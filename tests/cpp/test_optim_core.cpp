// Streams, options, functions at their optima, the ask/tell contract.
#include <doctest/doctest.h>
#include <omp.h>

#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <vector>

#include "iaofc/optim/ao.hpp"
#include "iaofc/optim/driver.hpp"
#include "iaofc/optim/evaluator.hpp"
#include "iaofc/optim/functions.hpp"
#include "iaofc/optim/registry.hpp"
#include "iaofc/optim/stream.hpp"

using namespace iaofc::optim;

TEST_CASE("Stream is a pure function of its key with uniform and normal moments") {
  Stream a(7, 1, 2, 3, 4), b(7, 1, 2, 3, 4), c(7, 1, 2, 4, 4);
  bool differs = false;
  for (int k = 0; k < 100; ++k) {
    const double x = a.uniform();
    CHECK(x == b.uniform());
    differs = differs || x != c.uniform();
    CHECK(x >= 0.0);
    CHECK(x < 1.0);
  }
  CHECK(differs);
  Stream n(1, 0, 0, 0, 0);
  double s = 0, s2 = 0;
  const int M = 200000;
  for (int k = 0; k < M; ++k) {
    const double z = n.normal();
    s += z;
    s2 += z * z;
  }
  CHECK(std::abs(s / M) < 0.01);
  CHECK(std::abs(s2 / M - 1.0) < 0.02);
}

TEST_CASE("levy_sigma matches the closed form for beta = 1.5") {
  // Gamma(2.5) = 1.32934038817913702, Gamma(1.25) = 0.906402477055477
  const double num = 1.32934038817913702 * std::sin(M_PI * 0.75);
  const double den = 0.906402477055477 * 1.5 * std::pow(2.0, 0.25);
  CHECK(levy_sigma(1.5) == doctest::Approx(std::pow(num / den, 1.0 / 1.5)).epsilon(1e-14));
  CHECK(levy_sigma(1.5) == doctest::Approx(0.6965745025576967).epsilon(1e-12));
}

TEST_CASE("cbrt_positive agrees with std::cbrt to a few ulp over the whole range") {
  Stream r(3, 0, 0, 0, 0);
  for (int k = 0; k < 200000; ++k) {
    const double z = r.normal();
    const double x = k % 2 ? z * z : std::exp(r.uniform(-600.0, 600.0));
    CAPTURE(x);
    CHECK(std::abs(cbrt_positive(x) - std::cbrt(x)) <= 1e-15 * std::cbrt(x));
  }
  CHECK(cbrt_positive(0.0) == 0.0);
  CHECK(cbrt_positive(8.0) == doctest::Approx(2.0).epsilon(1e-15));
}

TEST_CASE("cbrt_positive_n gives cbrt_positive's bits on every element (both kernels, every tail)") {
  Stream r(5, 0, 0, 0, 0);
  std::vector<double> x(203), y;
  for (int k = 0; k < 203; ++k) {
    const double z = r.normal();
    x[k] = k % 3 == 0 ? z * z : std::exp(r.uniform(-600.0, 600.0));  // some outside [1e-100, 1e100]
  }
  x[7] = 0.0;
  x[8] = 1e-100;
  x[9] = 1e100;
  for (int n : {0, 1, 2, 3, 4, 5, 7, 30, 63, 64, 65, 203}) {
    y.assign(x.begin(), x.begin() + n);
    cbrt_positive_n(y.data(), n);
    for (int k = 0; k < n; ++k) {
      CAPTURE(n);
      CAPTURE(x[k]);
      REQUIRE(y[k] == cbrt_positive(x[k]));
    }
  }
}

TEST_CASE(
    "clip_rows_to_box is clip() on every entry, NaN and infinities included (every width, every tail)") {
  Stream r(8, 0, 0, 0, 0);
  for (int D = 1; D <= 11; ++D) {
    Vector lb(D), ub(D);
    for (int j = 0; j < D; ++j) {
      lb[j] = r.uniform(-3.0, 1.0);
      ub[j] = j % 5 == 4 ? lb[j] : lb[j] + r.uniform(0.0, 4.0);  // some of zero width
    }
    for (int rows : {0, 1, 3}) {
      RowMatrix X(rows, D);
      for (int i = 0; i < rows; ++i)
        for (int j = 0; j < D; ++j) {
          const int kind = static_cast<int>(r.below(6));
          X(i, j) = kind == 0   ? std::numeric_limits<double>::quiet_NaN()
                    : kind == 1 ? (r.uniform() < 0.5 ? -1.0 : 1.0) * std::numeric_limits<double>::infinity()
                    : kind == 2 ? lb[j]
                                : r.uniform(-6.0, 6.0);
        }
      RowMatrix Y = X;
      clip_rows_to_box(Y, lb, ub);
      for (int i = 0; i < rows; ++i)
        for (int j = 0; j < D; ++j) {
          const double v = X(i, j);
          const double want =
              v < lb[j] ? lb[j] : (v > ub[j] ? ub[j] : (v == v ? v : lb[j] + 0.5 * (ub[j] - lb[j])));
          CAPTURE(D);
          CAPTURE(v);
          REQUIRE(Y(i, j) == want);
        }
    }
  }
}

TEST_CASE("every function reaches its known optimum at x_opt") {
  for (const auto& name : BenchmarkFunction::names()) {
    BenchmarkFunction f(name);
    CAPTURE(name);
    REQUIRE(f.x_opt().size() == f.dim());
    const double v = f.value(f.x_opt().data());
    if (name == "F7") {
      CHECK(v >= 0.0);
      CHECK(v < 1.0);  // 0 + noise
    } else {
      CHECK(v == doctest::Approx(f.optimum()).epsilon(1e-6).scale(1.0));
    }
    if (f.id() <= 13) {
      BenchmarkFunction g(name, 10, 42u);
      CHECK(g.shifted());
      const double vs = g.value(g.x_opt().data());
      if (name == "F7") {
        CHECK(vs >= 0.0);
        CHECK(vs < 1.0);
      } else {
        CHECK(vs == doctest::Approx(g.optimum()).epsilon(1e-6).scale(1.0));
      }
      for (int j = 0; j < 10; ++j) {
        CHECK(g.x_opt()[j] >= g.lower()[j]);
        CHECK(g.x_opt()[j] <= g.upper()[j]);
      }
    }
  }
}

TEST_CASE("function errors name the problem") {
  CHECK_THROWS_WITH_AS(BenchmarkFunction("F99"), doctest::Contains("F99"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(BenchmarkFunction("F14", 3), doctest::Contains("fixed dimension 2"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(BenchmarkFunction("F15", 0, 3u), doctest::Contains("F1..F13"),
                       std::invalid_argument);
}

TEST_CASE("F7 noise is a deterministic function of the point and the noise seed") {
  BenchmarkFunction a("F7", 5), b("F7", 5, std::nullopt, 1);
  Vector x = Vector::Constant(5, 0.1);
  CHECK(a.value(x.data()) == a.value(x.data()));
  CHECK(a.value(x.data()) != b.value(x.data()));
}

TEST_CASE("options with unknown names or wrong types or values are rejected by name") {
  const Vector lb = Vector::Constant(3, -1), ub = Vector::Constant(3, 1);
  Settings s;
  CHECK_THROWS_WITH_AS(make_algorithm("NOPE", lb, ub, s, {}), doctest::Contains("NOPE"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(make_algorithm("IAO", lb, ub, s, {{"sdd", 0.1}}), doctest::Contains("'sdd'"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(make_algorithm("IAO", lb, ub, s, {{"obl", std::string("x")}}),
                       doctest::Contains("'obl'"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(make_algorithm("IAO", lb, ub, s, {{"sd", 2.0}}), doctest::Contains("'sd'"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(make_algorithm("AO", lb, ub, s, {{"variant", 1.0}}),
                       doctest::Contains("string"), std::invalid_argument);
  CHECK_THROWS_AS(make_algorithm("AO", lb, ub, s, {{"sd", 0.1}}), std::invalid_argument);
  Vector bad = ub;
  bad[1] = -2;
  CHECK_THROWS_WITH_AS(make_algorithm("AO", lb, bad, s, {}), doctest::Contains("dimension 1"),
                       std::invalid_argument);
}

TEST_CASE("ask/tell hands out clipped candidates and counts evaluations exactly") {
  BenchmarkFunction f("F1", 4);
  Settings s;
  s.pop_size = 7;
  s.max_iter = 20;
  s.max_evals = 100;
  auto algo = make_algorithm("IAO", f.lower(), f.upper(), s, {});
  long long asked = 0;
  while (!algo->done()) {
    RowMatrix X = algo->ask();
    if (algo->done()) break;
    CHECK((X.array() >= -100.0).all());
    CHECK((X.array() <= 100.0).all());
    Vector v(X.rows());
    f.evaluate_batch(X, v);
    asked += X.rows();
    if (asked == 7) CHECK_THROWS_AS(algo->tell(Vector(1)), std::invalid_argument);
    algo->tell(v);
  }
  CHECK(algo->nfev() == 100);
  CHECK(asked == 100);
  CHECK(algo->budget_exhausted());
  CHECK(algo->ask().rows() == 0);
  CHECK_THROWS_AS(algo->tell(Vector(0)), std::invalid_argument);
}

TEST_CASE("settings beyond what fits in memory, time or an int are refused by name") {
  // Found by tests/python/test_fuzz_boundaries.py: bounds (-1e308, 1e308) have an infinite
  // width, so the initial candidates were NaN (the objective was blamed); max_iter = INT_MAX
  // overflowed max_iter + 1 in run_many.
  const Vector lb = Vector::Constant(2, -1e308), ub = Vector::Constant(2, 1e308);
  CHECK_THROWS_WITH_AS(make_algorithm("AO", lb, ub, Settings{}, {}),
                       doctest::Contains("dimension 0: upper - lower overflows"), std::invalid_argument);
  const Vector l1 = Vector::Constant(2, -1e300), u1 = Vector::Constant(2, 1e300);
  CHECK_NOTHROW(make_algorithm("AO", l1, u1, Settings{}, {}));
  Settings s;
  s.pop_size = kMaxPopSize + 1;
  CHECK_THROWS_WITH_AS(make_algorithm("AO", l1, u1, s, {}), doctest::Contains("pop_size must be in [1, 1000000]"),
                       std::invalid_argument);
  s.pop_size = 100000;
  const Vector l2 = Vector::Constant(2000, -1), u2 = Vector::Constant(2000, 1);
  CHECK_THROWS_WITH_AS(make_algorithm("AO", l2, u2, s, {}), doctest::Contains("pop_size x dimension"),
                       std::invalid_argument);
  s.pop_size = 30;
  s.max_iter = 2147483647;
  CHECK_THROWS_WITH_AS(make_algorithm("AO", l1, u1, s, {}), doctest::Contains("max_iter must be in [0, 1000000000]"),
                       std::invalid_argument);
  BenchmarkFunction f("F1", 2);
  s.max_iter = 1;
  CHECK_THROWS_WITH_AS(run_many(f, "AO", {}, s, 2000000, 0), doctest::Contains("runs must be in"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(run_many(f, "AO", {}, s, 1, -1), doctest::Contains("first_run"), std::invalid_argument);
  CHECK(run_many(f, "AO", {}, s, 2, 2147483646).size() == 2);  // first_run + r does not overflow
  // libgomp ends the process when it cannot create a team's threads.
  CHECK_THROWS_WITH_AS(set_num_threads(100000), "set_num_threads: n must be in [1, 1024], got 100000",
                       std::invalid_argument);
}

TEST_CASE("NaN from the objective is an error") {
  const Vector lb = Vector::Constant(2, -1), ub = Vector::Constant(2, 1);
  auto algo = make_algorithm("AO", lb, ub, Settings{}, {});
  algo->ask();
  Vector v = Vector::Zero(30);
  v[3] = std::nan("");
  CHECK_THROWS_WITH_AS(algo->tell(v), doctest::Contains("candidate 3"), std::domain_error);
}
