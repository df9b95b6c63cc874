// PSO, a classic reference for users.
#pragma once
#include "iaofc/optim/algorithm.hpp"
#include "iaofc/optim/options.hpp"

namespace iaofc::optim {

// PSO (Kennedy & Eberhart 1995; inertia weight of Shi & Eberhart 1998): w decreases
// linearly from w_max to w_min, c1 = c2 = 2, velocity clamped to vmax * (ub - lb),
// personal bests kept in the population (so the population best is the global best).
class PSO : public Algorithm {
 public:
  PSO(const Vector& lower, const Vector& upper, const Settings& s, const Options& o);
  static std::vector<OptionSpec> option_specs();

 protected:
  void start() override;
  void propose(int step, RowMatrix& cand) override;
  bool accept(int step, const RowMatrix& cand, const Vector& f) override;

 private:
  double w_max_, w_min_, c1_, c2_, vmax_;
  RowMatrix x_, v_;
};

}  // namespace iaofc::optim
