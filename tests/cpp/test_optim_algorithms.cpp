// Every algorithm: solves a shifted sphere, ask/tell == native driver, same result for
// 1 and 2 threads, evaluation counts.
#include <doctest/doctest.h>
#include <omp.h>

#include "iaofc/optim/driver.hpp"
#include "iaofc/optim/functions.hpp"
#include "iaofc/optim/registry.hpp"

using namespace iaofc::optim;

namespace {
// A sphere around c = (1, -2, 0.5, 3, -1) in [-10, 10]^5, an independent problem.
class ShiftedSphere : public Problem {
 public:
  ShiftedSphere() : lb_(Vector::Constant(5, -10)), ub_(Vector::Constant(5, 10)), c_(5) {
    c_ << 1, -2, 0.5, 3, -1;
  }
  int dim() const override { return 5; }
  const Vector& lower() const override { return lb_; }
  const Vector& upper() const override { return ub_; }
  void evaluate_batch(const MatrixRef& X, VectorRef f) const override {
    for (Eigen::Index i = 0; i < X.rows(); ++i) f[i] = (X.row(i) - c_.transpose()).squaredNorm();
  }

 private:
  Vector lb_, ub_, c_;
};
}  // namespace

// Tolerances: AO's reference form and WOA multiply the best by random factors, so
// away from the origin they are much less precise than near it; 0.1 is what every
// algorithm must reach on the shifted sphere (WOA: 1.0), 1e-6 on the centred one (F1).
TEST_CASE("every algorithm solves a shifted 5-D sphere") {
  ShiftedSphere p;
  BenchmarkFunction f1("F1", 5);
  Settings s;
  s.pop_size = 30;
  s.max_iter = 300;
  s.seed = 3;
  for (const auto& m : methods()) {
    CAPTURE(m.name);
    auto algo = make_algorithm(m.name, p.lower(), p.upper(), s, {});
    run_iterations(*algo, p, 1000);
    CHECK(algo->iterations() == 300);
    CHECK(algo->history().size() == 300u);
    CHECK(algo->best_f() < (m.name == "WOA" ? 1.0 : 0.1));
    auto centred = make_algorithm(m.name, f1.lower(), f1.upper(), s, {});
    run_iterations(*centred, f1, 1000);
    CHECK(centred->best_f() < 1e-6);
    for (std::size_t k = 1; k < algo->history().size(); ++k)
      CHECK(algo->history()[k] <= algo->history()[k - 1]);
  }
}

TEST_CASE("ask/tell reproduces the native driver and 1 thread gives the 2-thread result") {
  BenchmarkFunction f("F10", 12, std::nullopt, 0, 60);  // costly enough to be split
  REQUIRE(f.min_parallel_batch() < 16);
  Settings s;
  s.pop_size = 64;
  s.max_iter = 40;
  s.seed = 11;
  for (const auto& m : methods()) {
    CAPTURE(m.name);
    auto native = make_algorithm(m.name, f.lower(), f.upper(), s, {});
    omp_set_num_threads(2);
    run_iterations(*native, f, 7);  // in chunks, as the binding does
    run_iterations(*native, f, 1000);
    omp_set_num_threads(1);
    auto one = make_algorithm(m.name, f.lower(), f.upper(), s, {});
    run_iterations(*one, f, 1000);
    omp_set_num_threads(2);
    auto manual = make_algorithm(m.name, f.lower(), f.upper(), s, {});
    while (!manual->done()) {
      RowMatrix X = manual->ask();
      if (manual->done()) break;
      Vector v(X.rows());
      for (Eigen::Index i = 0; i < X.rows(); ++i) v[i] = f.value(X.row(i).data());
      manual->tell(v);
    }
    CHECK(native->best_f() == manual->best_f());
    CHECK(native->best_f() == one->best_f());
    CHECK(native->best_x() == manual->best_x());
    CHECK(native->best_x() == one->best_x());
    CHECK(native->nfev() == manual->nfev());
    CHECK(native->history() == one->history());
  }
}

TEST_CASE("run_many run r equals a single run with run key r for any thread count") {
  BenchmarkFunction f("F9", 6);
  Settings s;
  s.pop_size = 20;
  s.max_iter = 30;
  s.seed = 5;
  omp_set_num_threads(2);
  const auto many = run_many(f, "IAO", {}, s, 4);
  omp_set_num_threads(1);
  const auto many1 = run_many(f, "IAO", {}, s, 4);
  omp_set_num_threads(2);
  for (int r = 0; r < 4; ++r) {
    Settings sr = s;
    sr.run = r;
    auto a = make_algorithm("IAO", f.lower(), f.upper(), sr, {});
    run_iterations(*a, f, 1000);
    CHECK(many[r].fun == a->best_f());
    CHECK(many1[r].fun == a->best_f());
    CHECK(many[r].history == a->history());
  }
  CHECK(many[0].fun != many[1].fun);
}

TEST_CASE("evaluations per iteration are counted exactly") {
  BenchmarkFunction f("F1", 5);
  Settings s;
  s.pop_size = 10;
  s.max_iter = 9;  // t <= 6 explores, t = 7..9 exploits
  auto count = [&](const std::string& m) {
    auto a = make_algorithm(m, f.lower(), f.upper(), s, {});
    run_iterations(*a, f, 100);
    return a->nfev();
  };
  CHECK(count("AO") == 10 + 9 * 10);
  CHECK(count("AO+OBL") == 10 + 9 * 11);           // + one perturbed best
  CHECK(count("AO+danger") == 10 + 9 * 12);        // + round(0.2 * 10) scouts
  CHECK(count("IAO") == 10 + 9 * 13);
  CHECK(count("SSA") == 10 + 9 * (2 + 8 + 2));     // producers, followers, scouts
  CHECK(count("DE") == 10 + 9 * 10);
}
