// Problem: what an optimizer minimises. A box [lower, upper] in R^D and a batch
// objective f(X) for a population X (N x D, one candidate per row).
//
// Thread-safety contract (who parallelises):
//  * evaluate_batch is const and must be safe to call concurrently from several
//    threads on disjoint row blocks of different X / f (no shared mutable state,
//    or state guarded by the problem itself).
//  * By default the BatchEvaluator (evaluator.hpp) splits the population into row
//    blocks and calls evaluate_batch from an OpenMP parallel loop. Cheap analytic
//    problems (F1-F23) rely on this.
//  * A problem that parallelises its own batch (e.g. the tuning layer's
//    NavigationProblem, which runs one episode per thread with per-thread
//    workspaces) returns true from parallelises_batch(); the evaluator then calls it
//    once with the whole population from a single thread and does not open a
//    parallel region itself. Such a problem must still give results that do not
//    depend on the number of threads.
//  * min_parallel_batch() lets a cheap problem ask for serial evaluation of small
//    batches (the split never changes values, only speed).
//  * A problem that is not thread-safe at all returns false from thread_safe();
//    it is then evaluated serially.
//  * evaluate_batch must be deterministic (same rows -> same values) and must not
//    throw for points inside the box; a NaN result is reported to the user as an
//    error by the driver.
#pragma once
#include <Eigen/Core>
#include <cstddef>
#include <string>

namespace iaofc::optim {

// A population: one candidate per row, row-major so that a row is contiguous and a
// C-ordered numpy array maps onto it without a copy.
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Vector = Eigen::VectorXd;
using MatrixRef = Eigen::Ref<const RowMatrix>;
using VectorRef = Eigen::Ref<Vector>;

class Problem {
 public:
  virtual ~Problem() = default;
  // Number of decision variables D.
  virtual int dim() const = 0;
  // Per-dimension bounds (length D, lower <= upper).
  virtual const Vector& lower() const = 0;
  virtual const Vector& upper() const = 0;
  // f(i) = objective of row i of X, for i = 0..X.rows()-1. X.cols() == dim().
  virtual void evaluate_batch(const MatrixRef& X, VectorRef f) const = 0;
  // See the contract above.
  virtual bool parallelises_batch() const { return false; }
  virtual bool thread_safe() const { return true; }
  // Smallest batch worth splitting over threads: cheap analytic functions return a
  // large number so small populations are evaluated serially (opening a parallel
  // region costs more than evaluating them). Never changes results, only speed.
  virtual long long min_parallel_batch() const { return 2; }
  // A problem that parallelises its own batch: the threads it uses (1: it runs serially).
  virtual int batch_threads() const { return 1; }
  virtual std::string name() const { return "problem"; }
};

}  // namespace iaofc::optim
