// WOA, a classic reference for users (its spiral is part of IAO).
#pragma once
#include "iaofc/optim/algorithm.hpp"
#include "iaofc/optim/options.hpp"

namespace iaofc::optim {

// WOA (Mirjalili & Lewis 2016): a = 2 - 2t/T, scalar A, C per whale; p < 0.5:
// encircle the best (|A| < 1) or a random whale (|A| >= 1); else the logarithmic
// spiral (b = 1, l ~ U[a2, 1], a2 from -1 to -2,
// as in WOA.m). No greedy selection.
class WOA : public Algorithm {
 public:
  WOA(const Vector& lower, const Vector& upper, const Settings& s, const Options& o);
  static std::vector<OptionSpec> option_specs() { return {}; }

 protected:
  void propose(int step, RowMatrix& cand) override;
  bool accept(int step, const RowMatrix& cand, const Vector& f) override;
};

}  // namespace iaofc::optim
