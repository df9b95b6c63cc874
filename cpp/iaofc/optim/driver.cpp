#include "iaofc/optim/driver.hpp"

#include <omp.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "iaofc/core/first_error.hpp"
#include "iaofc/optim/evaluator.hpp"
#include "iaofc/optim/registry.hpp"
#include "iaofc/optim/speculation.hpp"

namespace iaofc::optim {

int run_iterations(Algorithm& algo, const Problem& problem, int iterations,
                   const std::function<bool()>& stop) {
  if (problem.dim() != algo.dim())
    throw std::invalid_argument("problem has dimension " + std::to_string(problem.dim()) +
                                " but the algorithm was set up for " + std::to_string(algo.dim()));
  BatchEvaluator evaluate(problem);
  Vector f;
  const int start = algo.iterations();
  while (!algo.done() && algo.iterations() - start < iterations) {
    if (stop && stop()) break;
    MatrixRef X = algo.ask();
    if (algo.done()) break;
    if (f.size() < X.rows()) f.resize(X.rows());  // grows once, then reused
    auto fx = f.head(X.rows());
    // A batch too small to share the threads: evaluate the guessed next one beside it.
    const bool guess = X.rows() < 2 && evaluate.parallel(X.rows() + algo.pop_size());
    algo.speculation().evaluate(algo, &problem, X, fx, guess, evaluate);
    algo.tell(fx);
  }
  return algo.iterations() - start;
}

std::vector<RunResult> run_many(const Problem& problem, const std::string& method,
                                const Options& options, Settings settings, int runs,
                                int first_run, const std::function<void()>& interrupt_check) {
  if (runs < 1 || runs > 1000000)
    throw std::invalid_argument("runs must be in [1, 1000000], got " + std::to_string(runs));
  if (first_run < 0) throw std::invalid_argument("first_run must be >= 0, got " + std::to_string(first_run));
  // Validate method and options once, before any thread starts.
  make_algorithm(method, problem.lower(), problem.upper(), settings, options);
  std::vector<RunResult> out(runs);
  core::FirstError errors;  // the first one stops every run at its next iteration
  std::atomic<int> next{0}, finished{0};
  auto check = [&] {  // only on the calling thread (OpenMP's thread 0), which owns the GIL
    if (!interrupt_check || omp_get_thread_num() != 0) return;
    try {
      interrupt_check();
    } catch (...) {
      errors.capture();
    }
  };
  auto stop = [&]() -> bool {
    check();
    return errors.failed();
  };
  // A work queue instead of "omp for", so that the calling thread, out of runs, keeps
  // checking for interrupts while the others finish theirs.
#pragma omp parallel
  {
    for (int r; (r = next.fetch_add(1)) < runs; finished.fetch_add(1)) {
      if (errors.failed()) continue;
      try {
        const auto t0 = std::chrono::steady_clock::now();
        Settings s = settings;
        s.run = static_cast<std::uint64_t>(first_run) + static_cast<std::uint64_t>(r);
        auto algo = make_algorithm(method, problem.lower(), problem.upper(), s, options);
        run_iterations(*algo, problem, algo->max_iter() + 1, stop);
        if (errors.failed()) continue;
        RunResult& res = out[r];
        res.x = algo->best_x();
        res.fun = algo->best_f();
        res.nfev = algo->nfev();
        res.nit = algo->iterations();
        res.history = algo->history();
        res.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      } catch (...) {
        errors.capture();
      }
    }
    if (interrupt_check && omp_get_thread_num() == 0)
      while (finished.load() < runs && !errors.failed()) {
        check();
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
  }
  errors.rethrow();
  return out;
}

}  // namespace iaofc::optim
