// PSOGWO, the PSO/GWO hybrid the paper compares against.
#pragma once
#include "iaofc/optim/algorithm.hpp"
#include "iaofc/optim/options.hpp"
#include "iaofc/optim/leaders.hpp"

namespace iaofc::optim {

// PSOGWO (Singh & Singh 2017): velocity starts at 0.3 randn, w = 0.5 + rand/2 once
// per run, a = 2 - 2t/T; per dimension X_k = leader_k - A |0.5 leader_k - w X|,
// A = 2a r1 - a, and v = w (v + 0.5 r1 (X1 - X) + 0.5 r2 (X2 - X) + 0.5 r3 (X3 - X)),
// X += v. No greedy selection.
class PSOGWO : public Algorithm {
 public:
  PSOGWO(const Vector& lower, const Vector& upper, const Settings& s, const Options& o);
  static std::vector<OptionSpec> option_specs() { return {}; }

 protected:
  void start() override;
  void propose(int step, RowMatrix& cand) override;
  bool accept(int step, const RowMatrix& cand, const Vector& f) override;

 private:
  Leaders lead_;
  RowMatrix v_;
  double w_ = 0.75;
};

}  // namespace iaofc::optim
