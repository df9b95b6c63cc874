// BatchEvaluator: evaluates a population on a Problem, in parallel with OpenMP
// unless the problem parallelises its own batch, is not thread-safe, or we are
// already inside a parallel region (e.g. many runs in parallel, driver.hpp).
// Every row is written by exactly one thread, so values never depend on threads.
#pragma once
#include "iaofc/optim/problem.hpp"

namespace iaofc::optim {

// Set / get the number of OpenMP threads used by iaofc::optim (omp_set_num_threads).
void set_num_threads(int n);
int num_threads();

class BatchEvaluator {
 public:
  explicit BatchEvaluator(const Problem& p) : p_(p) {}
  void operator()(const MatrixRef& X, VectorRef f) const;
  // Whether a batch of n rows runs on more than one thread (then idle threads can evaluate
  // a guessed next batch, optim/speculation.hpp).
  bool parallel(Eigen::Index n) const;

 private:
  const Problem& p_;
};

}  // namespace iaofc::optim
