// Classic references for users: PSO, GWO, WOA, DE - and PSOGWO, the PSO/GWO hybrid
// the paper compares against. One class each; implementations in classic.cpp.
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

// Three leaders (alpha, beta, delta) = the three best points seen so far (a new
// point pushes the lower leaders down), shared by GWO and PSOGWO.
struct Leaders {
  Vector x[3];
  double f[3];
  void reset(int D);
  void offer(const Eigen::Ref<const Vector>& x, double fx);
};

// GWO (Mirjalili et al. 2014): a = 2 - 2t/T, X = mean of the three leader moves
// X_k = leader_k - A |C leader_k - X|, A = 2a r1 - a, C = 2 r2 per dimension; no
// greedy selection (wolves move).
class GWO : public Algorithm {
 public:
  GWO(const Vector& lower, const Vector& upper, const Settings& s, const Options& o);
  static std::vector<OptionSpec> option_specs() { return {}; }

 protected:
  void start() override;
  void propose(int step, RowMatrix& cand) override;
  bool accept(int step, const RowMatrix& cand, const Vector& f) override;

 private:
  Leaders lead_;
};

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
