// DE, a classic reference for users.
#pragma once
#include "iaofc/optim/algorithm.hpp"
#include "iaofc/optim/options.hpp"

namespace iaofc::optim {

// DE/rand/1/bin (Storn & Price 1997), greedy one-to-one selection.
class DE : public Algorithm {
 public:
  DE(const Vector& lower, const Vector& upper, const Settings& s, const Options& o);
  static std::vector<OptionSpec> option_specs();

 protected:
  void propose(int step, RowMatrix& cand) override;
  bool accept(int step, const RowMatrix& cand, const Vector& f) override;

 private:
  double F_, CR_;
};

}  // namespace iaofc::optim
