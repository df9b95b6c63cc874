#include "iaofc/optim/driver.hpp"

#include <omp.h>

#include <chrono>
#include <exception>
#include <stdexcept>

#include "iaofc/optim/evaluator.hpp"
#include "iaofc/optim/registry.hpp"

namespace iaofc::optim {

int run_iterations(Algorithm& algo, const Problem& problem, int iterations) {
  if (problem.dim() != algo.dim())
    throw std::invalid_argument("problem has dimension " + std::to_string(problem.dim()) +
                                " but the algorithm was set up for " + std::to_string(algo.dim()));
  BatchEvaluator evaluate(problem);
  Vector f;
  const int start = algo.iterations();
  while (!algo.done() && algo.iterations() - start < iterations) {
    MatrixRef X = algo.ask();
    if (algo.done()) break;
    if (f.size() < X.rows()) f.resize(X.rows());  // grows once, then reused
    auto fx = f.head(X.rows());
    evaluate(X, fx);
    algo.tell(fx);
  }
  return algo.iterations() - start;
}

std::vector<RunResult> run_many(const Problem& problem, const std::string& method,
                                const Options& options, Settings settings, int runs,
                                int first_run) {
  if (runs < 1 || runs > 1000000)
    throw std::invalid_argument("runs must be in [1, 1000000], got " + std::to_string(runs));
  if (first_run < 0) throw std::invalid_argument("first_run must be >= 0, got " + std::to_string(first_run));
  // Validate method and options once, before any thread starts.
  make_algorithm(method, problem.lower(), problem.upper(), settings, options);
  std::vector<RunResult> out(runs);
  std::exception_ptr error;
#pragma omp parallel for schedule(dynamic, 1)
  for (int r = 0; r < runs; ++r) {
    try {
      const auto t0 = std::chrono::steady_clock::now();
      Settings s = settings;
      s.run = static_cast<std::uint64_t>(first_run) + static_cast<std::uint64_t>(r);
      auto algo = make_algorithm(method, problem.lower(), problem.upper(), s, options);
      run_iterations(*algo, problem, algo->max_iter() + 1);
      RunResult& res = out[r];
      res.x = algo->best_x();
      res.fun = algo->best_f();
      res.nfev = algo->nfev();
      res.nit = algo->iterations();
      res.history = algo->history();
      res.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    } catch (...) {
#pragma omp critical(iaofc_optim_run_many)
      if (!error) error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
  return out;
}

}  // namespace iaofc::optim
