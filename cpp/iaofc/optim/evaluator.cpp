#include "iaofc/optim/evaluator.hpp"

#include <omp.h>

#include <stdexcept>
#include <string>

#include "iaofc/core/first_error.hpp"
#include "iaofc/core/threads.hpp"

namespace iaofc::optim {

void set_num_threads(int n) {
  if (n < 1 || n > core::kMaxThreads)
    throw std::invalid_argument("set_num_threads: n must be in [1, " + std::to_string(core::kMaxThreads) +
                                "], got " + std::to_string(n));
  omp_set_num_threads(n);
}

int num_threads() { return omp_get_max_threads(); }

bool BatchEvaluator::parallel(Eigen::Index n) const {
  if (p_.parallelises_batch()) return p_.batch_threads() > 1 && n > 1;
  const int threads = omp_in_parallel() ? 1 : omp_get_max_threads();
  return p_.thread_safe() && threads > 1 && n >= 2 && n >= p_.min_parallel_batch();
}

void BatchEvaluator::operator()(const MatrixRef& X, VectorRef f) const {
  const Eigen::Index n = X.rows();
  const int threads = omp_in_parallel() ? 1 : omp_get_max_threads();
  if (p_.parallelises_batch() || !p_.thread_safe() || threads == 1 || n < 2 ||
      n < p_.min_parallel_batch()) {
    p_.evaluate_batch(X, f);
    return;
  }
  // A few blocks per thread: coarse enough to amortise the virtual call, fine
  // enough to balance problems whose cost varies between rows.
  const Eigen::Index blocks = std::min<Eigen::Index>(n, 4 * threads);
  core::FirstError errors;  // nothing may leave the parallel region (std::terminate)
#pragma omp parallel for schedule(dynamic, 1)
  for (Eigen::Index b = 0; b < blocks; ++b) {
    const Eigen::Index begin = b * n / blocks, end = (b + 1) * n / blocks;
    if (end <= begin) continue;
    errors.run([&] { p_.evaluate_batch(X.middleRows(begin, end - begin), f.segment(begin, end - begin)); });
  }
  errors.rethrow();
}

}  // namespace iaofc::optim
