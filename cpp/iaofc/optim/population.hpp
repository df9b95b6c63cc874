// Population: the agents an algorithm keeps (positions, fitness) and the small
// queries every algorithm needs (best, worst, mean, greedy replacement).
#pragma once
#include "iaofc/optim/problem.hpp"

namespace iaofc::optim {

struct Population {
  RowMatrix X;  // N x D
  Vector f;     // N

  int size() const { return static_cast<int>(X.rows()); }
  int dim() const { return static_cast<int>(X.cols()); }
  // Lowest index among ties, so the choice is deterministic.
  int argbest() const {
    int b = 0;
    for (int i = 1; i < size(); ++i)
      if (f[i] < f[b]) b = i;
    return b;
  }
  int argworst() const {
    int w = 0;
    for (int i = 1; i < size(); ++i)
      if (f[i] > f[w]) w = i;
    return w;
  }
  // Replace agent i by a candidate if strictly better; returns whether it did.
  template <class Row>
  bool greedy(int i, const Row& x, double fx) {
    if (fx < f[i]) {
      X.row(i) = x;
      f[i] = fx;
      return true;
    }
    return false;
  }
};

}  // namespace iaofc::optim
