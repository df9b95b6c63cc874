// Seeding the initial population (Settings::x0): seeded rows are the first evaluated
// candidates (clipped), the other individuals are unchanged, a run started at the optimum
// keeps it, results do not depend on the thread count, bad seeds are rejected by name.
#include <doctest/doctest.h>
#include <omp.h>

#include <cmath>
#include <limits>

#include "iaofc/optim/driver.hpp"
#include "iaofc/optim/functions.hpp"
#include "iaofc/optim/registry.hpp"

using namespace iaofc::optim;

namespace {
RowMatrix first_batch(const std::string& method, const Vector& lb, const Vector& ub,
                      const Settings& s) {
  auto a = make_algorithm(method, lb, ub, s, {});
  return RowMatrix(a->ask());
}
}  // namespace

TEST_CASE("x0 rows replace the first random individuals, clipped; the rest are unchanged") {
  const Vector lb = Vector::Constant(3, -2), ub = Vector::Constant(3, 2);
  Settings s;
  s.pop_size = 6;
  s.seed = 4;
  const RowMatrix plain = first_batch("IAO", lb, ub, s);
  s.x0.resize(2, 3);
  s.x0 << 0.5, -1.0, 1.5,  //
      7.0, -9.0, 0.25;     // outside the box in two columns
  const RowMatrix seeded = first_batch("IAO", lb, ub, s);
  REQUIRE(seeded.rows() == 6);
  CHECK(seeded(0, 0) == 0.5);
  CHECK(seeded(0, 1) == -1.0);
  CHECK(seeded(0, 2) == 1.5);
  CHECK(seeded(1, 0) == 2.0);
  CHECK(seeded(1, 1) == -2.0);
  CHECK(seeded(1, 2) == 0.25);
  CHECK(seeded.bottomRows(4) == plain.bottomRows(4));
  CHECK(seeded.topRows(2) != plain.topRows(2));
}

TEST_CASE("without x0 the run is the same as with an empty x0") {
  BenchmarkFunction f("F9", 4);
  Settings s;
  s.pop_size = 10;
  s.max_iter = 15;
  s.seed = 2;
  auto a = make_algorithm("IAO", f.lower(), f.upper(), s, {});
  run_iterations(*a, f, 100);
  s.x0 = RowMatrix(0, 4);
  auto b = make_algorithm("IAO", f.lower(), f.upper(), s, {});
  run_iterations(*b, f, 100);
  CHECK(a->history() == b->history());
  CHECK(a->best_x() == b->best_x());
}

TEST_CASE("every algorithm started at the optimum returns it") {
  // A sphere around c: seeded with c, no algorithm may end worse than f(c) = 0.
  const Vector lb = Vector::Constant(4, -10), ub = Vector::Constant(4, 10);
  Vector c(4);
  c << 1.25, -3.5, 0.75, 6.0;
  class Sphere : public Problem {
   public:
    Sphere(Vector lb, Vector ub, Vector c) : lb_(lb), ub_(ub), c_(c) {}
    int dim() const override { return 4; }
    const Vector& lower() const override { return lb_; }
    const Vector& upper() const override { return ub_; }
    void evaluate_batch(const MatrixRef& X, VectorRef f) const override {
      for (Eigen::Index i = 0; i < X.rows(); ++i) f[i] = (X.row(i) - c_.transpose()).squaredNorm();
    }

   private:
    Vector lb_, ub_, c_;
  } p(lb, ub, c);
  Settings s;
  s.pop_size = 8;
  s.max_iter = 10;
  s.seed = 9;
  s.x0 = c.transpose();
  for (const auto& m : methods()) {
    CAPTURE(m.name);
    auto a = make_algorithm(m.name, lb, ub, s, {});
    run_iterations(*a, p, 100);
    CHECK(a->best_f() == 0.0);
    CHECK(a->best_x() == c);
    CHECK(a->history().front() == 0.0);
  }
}

TEST_CASE("with x0, 1 thread gives the 2-thread result and run_many matches single runs") {
  BenchmarkFunction f("F10", 12, std::nullopt, 0, 60);  // costly enough to be split
  Settings s;
  s.pop_size = 64;
  s.max_iter = 20;
  s.seed = 13;
  s.x0 = RowMatrix::Constant(3, 12, 0.5);
  s.x0.row(1).setConstant(-1.0);
  s.x0.row(2).setLinSpaced(12, -3.0, 3.0);
  for (const std::string m : {"IAO", "PSOGWO", "LSSA", "EOSMICOA"}) {
    CAPTURE(m);
    omp_set_num_threads(2);
    auto two = make_algorithm(m, f.lower(), f.upper(), s, {});
    run_iterations(*two, f, 1000);
    omp_set_num_threads(1);
    auto one = make_algorithm(m, f.lower(), f.upper(), s, {});
    run_iterations(*one, f, 1000);
    omp_set_num_threads(2);
    CHECK(one->history() == two->history());
    CHECK(one->best_x() == two->best_x());
  }
  const auto many = run_many(f, "IAO", {}, s, 2);
  for (int r = 0; r < 2; ++r) {
    Settings sr = s;
    sr.run = r;
    auto a = make_algorithm("IAO", f.lower(), f.upper(), sr, {});
    run_iterations(*a, f, 1000);
    CHECK(many[r].history == a->history());
  }
}

TEST_CASE("invalid x0 is rejected naming the problem") {
  const Vector lb = Vector::Constant(3, -1), ub = Vector::Constant(3, 1);
  Settings s;
  s.pop_size = 4;
  s.x0 = RowMatrix::Zero(1, 2);
  CHECK_THROWS_WITH_AS(make_algorithm("AO", lb, ub, s, {}),
                       doctest::Contains("2 columns but the problem has dimension 3"),
                       std::invalid_argument);
  s.x0 = RowMatrix::Zero(5, 3);
  CHECK_THROWS_WITH_AS(make_algorithm("AO", lb, ub, s, {}),
                       doctest::Contains("5 rows but pop_size is 4"), std::invalid_argument);
  s.x0 = RowMatrix::Zero(2, 3);
  s.x0(1, 2) = std::nan("");
  CHECK_THROWS_WITH_AS(make_algorithm("IAO", lb, ub, s, {}),
                       doctest::Contains("row 1, column 2 is not finite"), std::invalid_argument);
  s.x0(1, 2) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH_AS(make_algorithm("IAO", lb, ub, s, {}), doctest::Contains("row 1, column 2"),
                       std::invalid_argument);
}
