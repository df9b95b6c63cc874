// evaluate_batch: many input rows through one FuzzySystem. Header-only so that the
// OpenMP pragma is compiled by the including target: parallel where that target uses
// OpenMP (the Python extension), serial elsewhere (the embeddable engine has no OpenMP).
#pragma once
#include <cstddef>
#include <stdexcept>
#include <string>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "iaofc/core/first_error.hpp"
#include "iaofc/core/threads.hpp"
#include "iaofc/fuzzy/fuzzy_system.hpp"

namespace iaofc::fuzzy {

// Maximum number of threads evaluate_batch would use (1 without OpenMP).
inline int batch_max_threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

// Most threads a batch may be asked for: the library's limit (core/threads.hpp).
constexpr int kMaxBatchThreads = core::kMaxThreads;

// The team size for num_threads (<= 0: OpenMP's default); throws std::invalid_argument above
// kMaxBatchThreads.
inline int batch_threads(int num_threads) {
  if (num_threads > kMaxBatchThreads)
    throw std::invalid_argument("num_threads must be at most " + std::to_string(kMaxBatchThreads) + ", got " +
                                std::to_string(num_threads));
  return num_threads > 0 ? num_threads : batch_max_threads();
}

// X: n_rows x num_inputs (row-major); y: n_rows x num_outputs (row-major).
// num_threads <= 0 means OpenMP's default. Inputs are checked (finite) before any work.
inline void evaluate_batch(const FuzzySystem& sys, const double* X, std::size_t n_rows, double* y,
                           TypeReduction method, int num_threads = 0) {
  const std::size_t ni = sys.num_inputs(), no = sys.num_outputs();
  for (std::size_t i = 0; i < n_rows; ++i) sys.check_inputs(X + i * ni);
  const long n = static_cast<long>(n_rows);
  const int threads = batch_threads(num_threads);
  (void)threads;
  // No exception may leave the parallel region (std::terminate): the first one is kept and
  // rethrown after it; a thread that failed skips its remaining rows.
  core::FirstError errors;
#pragma omp parallel num_threads(threads) if (n > 64)
  {
    Workspace ws;
    bool ok = errors.run([&] { ws = sys.make_workspace(); });  // one per thread, reused for every row
#pragma omp for schedule(static)
    for (long i = 0; i < n; ++i) {
      if (!ok) continue;
      ok = errors.run([&] { sys.evaluate(X + i * ni, y + i * no, ws, method); });
    }
  }
  errors.rethrow();
}

inline void evaluate_batch(const FuzzySystem& sys, const double* X, std::size_t n_rows, double* y) {
  evaluate_batch(sys, X, n_rows, y, sys.type_reduction());
}

// Interval variant: y_lower and y_upper are n_rows x num_outputs.
inline void evaluate_batch_interval(const FuzzySystem& sys, const double* X, std::size_t n_rows,
                                    double* y_lower, double* y_upper, TypeReduction method,
                                    int num_threads = 0) {
  const std::size_t ni = sys.num_inputs(), no = sys.num_outputs();
  for (std::size_t i = 0; i < n_rows; ++i) sys.check_inputs(X + i * ni);
  const long n = static_cast<long>(n_rows);
  const int threads = batch_threads(num_threads);
  (void)threads;
  core::FirstError errors;  // as in evaluate_batch: nothing leaves the parallel region
#pragma omp parallel num_threads(threads) if (n > 64)
  {
    Workspace ws;
    std::vector<Interval> buf;  // per thread, once
    bool ok = errors.run([&] {
      ws = sys.make_workspace();
      buf.resize(no);
    });
#pragma omp for schedule(static)
    for (long i = 0; i < n; ++i) {
      if (!ok) continue;
      ok = errors.run([&] {
        sys.evaluate_interval(X + i * ni, buf.data(), ws, method);
        for (std::size_t o = 0; o < no; ++o) {
          y_lower[i * no + o] = buf[o].lower;
          y_upper[i * no + o] = buf[o].upper;
        }
      });
    }
  }
  errors.rethrow();
}

}  // namespace iaofc::fuzzy
