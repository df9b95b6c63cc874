// Speculation (optim/speculation.hpp): a driver that evaluates IAO's guessed next batch
// beside its one-candidate perturbation gives exactly the run of a plain ask/tell loop.
#include <doctest/doctest.h>

#include <atomic>
#include <cmath>

#include "iaofc/optim/driver.hpp"
#include "iaofc/optim/registry.hpp"

using namespace iaofc::optim;

namespace {
// A sphere that says it runs its batches on two threads (so the driver guesses), counting
// the rows it evaluates.
class CountingSphere : public Problem {
 public:
  CountingSphere(int d, bool parallel) : lo_(Vector::Constant(d, -5.0)), hi_(Vector::Constant(d, 5.0)), parallel_(parallel) {}
  int dim() const override { return static_cast<int>(lo_.size()); }
  const Vector& lower() const override { return lo_; }
  const Vector& upper() const override { return hi_; }
  void evaluate_batch(const MatrixRef& X, VectorRef f) const override {
    rows += X.rows();
    for (Eigen::Index i = 0; i < X.rows(); ++i) f[i] = X.row(i).squaredNorm() + std::sin(3.0 * X(i, 0));
  }
  bool parallelises_batch() const override { return true; }
  int batch_threads() const override { return parallel_ ? 2 : 1; }
  mutable std::atomic<long long> rows{0};

 private:
  Vector lo_, hi_;
  bool parallel_;
};

Settings settings(std::uint64_t seed) {
  Settings s;
  s.pop_size = 12;
  s.max_iter = 80;
  s.seed = seed;
  return s;
}
}  // namespace

TEST_CASE("guessed batches change nothing: run_iterations in chunks equals a plain ask/tell loop") {
  for (const std::string method : {"IAO", "AO", "AO+OBL"}) {
    CAPTURE(method);
    CountingSphere plain_p(4, false), guess_p(4, true);
    auto plain = make_algorithm(method, plain_p.lower(), plain_p.upper(), settings(5), {});
    Vector f;
    while (!plain->done()) {
      MatrixRef X = plain->ask();
      if (plain->done()) break;
      f.resize(X.rows());
      plain_p.evaluate_batch(X, f);
      plain->tell(f);
    }
    auto guessed = make_algorithm(method, guess_p.lower(), guess_p.upper(), settings(5), {});
    // One iteration per call, as minimize with a callback does: the guess made at the end of
    // one call is used by the next.
    while (!guessed->done()) run_iterations(*guessed, guess_p, 1);
    CHECK(guessed->best_f() == plain->best_f());
    CHECK((guessed->best_x().array() == plain->best_x().array()).all());
    CHECK(guessed->history() == plain->history());
    CHECK(guessed->nfev() == plain->nfev());
    CHECK(plain_p.rows.load() == plain->nfev());
    if (method == "AO") {
      CHECK(guessed->speculation().guessed() == 0);  // one step per iteration: nothing to guess
    } else {
      // The perturbation of the best seldom succeeds on this problem: most guesses are used.
      CHECK(guessed->speculation().hits() > 20);
      CHECK(guess_p.rows.load() == guessed->nfev() + guessed->speculation().guessed() -
                                       guessed->speculation().hits() * settings(5).pop_size);
    }
  }
}

TEST_CASE("a guess is used only for the problem it was evaluated on") {
  CountingSphere a(3, true);
  CountingSphere b(3, true);
  auto algo = make_algorithm("IAO", a.lower(), a.upper(), settings(2), {});
  // Run until a guess is held (the perturbation has failed for a while), then switch problems.
  while (!algo->done() && algo->speculation().guessed() == 0) run_iterations(*algo, a, 1);
  REQUIRE(algo->speculation().guessed() > 0);
  const long long hits = algo->speculation().hits();
  const long long before = b.rows.load();
  run_iterations(*algo, b, 1);
  CHECK(algo->speculation().hits() == hits);       // not handed to problem b
  CHECK(b.rows.load() - before >= settings(2).pop_size);  // b evaluated its main step itself
}
