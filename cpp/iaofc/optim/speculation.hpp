// Speculation: evaluating, in the same batch as the rows an algorithm asked for, the rows it
// will ask for next if these change nothing (Algorithm::guess_next). IAO's perturbation asks
// for one candidate, which keeps one thread busy and the others idle; with its guess the
// next iteration's main step runs beside it. The guessed values are kept and handed out only
// if the next ask() returns exactly (bitwise) the guessed rows, and a problem's values
// depend on its rows only, so results are those of evaluating every batch when asked.
// Worth it only when the batch runs on several threads (the driver decides).
#pragma once
#include <cstring>

#include "iaofc/optim/problem.hpp"

namespace iaofc::optim {

class Speculation {
 public:
  // f = values of X, the rows algo just asked for; eval(rows, values) evaluates a batch of
  // `source` (held values are handed out for the same source only). guess: ask the
  // algorithm for its guess of the next batch and evaluate it too.
  template <class Algo, class Evaluate>
  void evaluate(Algo& algo, const void* source, const MatrixRef& X, VectorRef f, bool guess, Evaluate&& eval) {
    if (held_ && source == source_ && algo.tells() == tells_ && same_rows(X)) {
      held_ = false;
      f = values_;
      ++hits_;
      return;
    }
    held_ = false;
    if (guess && algo.guess_next(guess_)) {
      const Eigen::Index n = X.rows(), m = guess_.rows();
      both_.resize(n + m, X.cols());
      both_.topRows(n) = X;
      both_.bottomRows(m) = guess_;
      all_.resize(n + m);
      eval(MatrixRef(both_), VectorRef(all_));
      f = all_.head(n);
      values_ = all_.tail(m);
      held_ = true;
      source_ = source;
      tells_ = algo.tells() + 1;  // valid for the ask after this batch's tell only
      guessed_ += m;
      return;
    }
    eval(X, f);
  }
  // Forget a held guess (e.g. before a replay).
  void clear() { held_ = false; }
  long long guessed() const { return guessed_; }  // rows evaluated ahead
  long long hits() const { return hits_; }        // guessed batches handed out

 private:
  bool same_rows(const MatrixRef& X) const {
    if (X.rows() != guess_.rows() || X.cols() != guess_.cols()) return false;
    for (Eigen::Index i = 0; i < X.rows(); ++i)
      if (std::memcmp(X.row(i).data(), guess_.row(i).data(), sizeof(double) * X.cols()) != 0) return false;
    return true;
  }
  bool held_ = false;
  const void* source_ = nullptr;
  long long tells_ = 0;
  RowMatrix guess_, both_;
  Vector all_, values_;
  long long guessed_ = 0, hits_ = 0;
};

}  // namespace iaofc::optim
