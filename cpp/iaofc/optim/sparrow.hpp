// The Sparrow Search Algorithm and the two SSA variants the paper compares with.
//
// SSA (Xue & Shen 2020): agents sorted by fitness; the best 20 % are producers
// (R2 < ST = 0.8: X exp(-i / (alpha T)), else X + Q L), the others followers (worse
// half: Q exp((X_worst - X) / i^2); better half: X_P + (|X - X_P| A+) L with
// A in {-1, 1}^D), then a random 20 % are scouts (danger warning). As in the
// authors' code every agent keeps its personal best (greedy), and producers,
// followers and scouts are evaluated in three steps of one iteration.
//
// LSSA: a reconstruction of "A Learning Sparrow Search Algorithm" (Ouyang, Zhu &
// Wang 2021), whose code is not public: producers also try their lens-imaging
// opposite X* = (lb+ub)/2 + (lb+ub)/(2k) - X/k, k = (1 + (t/T)^0.5)^10; the better
// follower half moves by a sine-cosine rule X + r1 sin|cos(r2) |r3 X_P - X|
// (r1 = 2 - 2t/T); SSA scouts; then a DE/best/1/bin local search (F = 0.5, CR = 0.9)
// proposes one point around the best. All greedy.
//
// FASSA: no paper defines this name publicly. iaofc's reconstruction is a
// firefly-perturbed SSA: after the SSA steps every sparrow other than the best takes
// a firefly move toward the best, X + beta0 exp(-gamma r^2)(X_best - X) +
// alpha0 0.97^t (rand - 1/2)(ub - lb), r the box-normalised distance, and keeps it if
// better.
#pragma once
#include "iaofc/optim/algorithm.hpp"
#include "iaofc/optim/options.hpp"

namespace iaofc::optim {

class SparrowSearch : public Algorithm {
 public:
  enum class Kind { SSA, LSSA, FASSA };
  SparrowSearch(Kind kind, const Vector& lower, const Vector& upper, const Settings& s,
                const Options& o);
  static std::vector<OptionSpec> option_specs(Kind kind);

 protected:
  void propose(int step, RowMatrix& cand) override;
  bool accept(int step, const RowMatrix& cand, const Vector& f) override;

 private:
  void producers(RowMatrix& cand);
  void followers(RowMatrix& cand);
  void scouts(RowMatrix& cand);
  void local_search(RowMatrix& cand);
  void fireflies(RowMatrix& cand);

  Kind kind_;
  double pd_, sd_, st_;
  double beta0_ = 1.0, gamma_ = 1.0, alpha0_ = 0.2;
  int n_producers_ = 1;
  std::vector<int> order_, rows_, scout_pick_;  // agents sorted by fitness; agent of each candidate row
  int target_ = 0;
};

}  // namespace iaofc::optim
