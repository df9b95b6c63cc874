// EOSMA, COA and EOSMICOA.
//
// EOSMA: after Yin, Luo & Zhou 2022 (equilibrium optimizer + slime mould algorithm);
// their code is not reproduced, this is iaofc's reconstruction. Per agent: with
// probability z a random restart; else with probability p = tanh|f_i - f_best| the
// SMA move around an equilibrium candidate, C_eq + v_b (W X_A - X_B), v_b ~
// U(-a, a), a = atanh(1 - t/T), W the SMA fitness weights; else the EO
// concentration update C_eq + (X - C_eq) F + (G / lambda)(1 - F) (a1 = 2, a2 = 1,
// GP = 0.5). C_eq is drawn from the pool of the 4 best agents and their mean.
// Greedy (EO's memory saving).
//
// COA (Dehghani et al. 2023, Coati Optimization Algorithm): phase 1, the first half
// climbs toward the iguana (the best), X + r (Iguana - I X), I in {1, 2}; the second
// half reacts to an iguana dropped at a random point G (evaluated), X + r (G - I X)
// if G is better, X + r (X - G) otherwise; phase 2, a local step within bounds that
// shrink as 1/t: X + (1 - 2r)(lb/t + r (ub/t - lb/t)). Greedy after each move.
//
// EOSMICOA: no paper defines this name publicly. iaofc's reconstruction: the EOSMA
// update for every agent, followed by COA's phase-2 local exploitation (the
// "improved COA" part), both greedy.
#pragma once
#include "iaofc/optim/algorithm.hpp"
#include "iaofc/optim/options.hpp"

namespace iaofc::optim {

class EOSMACOA : public Algorithm {
 public:
  enum class Kind { EOSMA, COA, EOSMICOA };
  EOSMACOA(Kind kind, const Vector& lower, const Vector& upper, const Settings& s,
           const Options& o);
  static std::vector<OptionSpec> option_specs(Kind kind);

 protected:
  void propose(int step, RowMatrix& cand) override;
  bool accept(int step, const RowMatrix& cand, const Vector& f) override;

 private:
  void eosma(RowMatrix& cand);
  void coa_phase1(RowMatrix& cand);
  void coa_phase1b(RowMatrix& cand);
  void coa_phase2(RowMatrix& cand);
  enum class Stage { EOSMA, COA1, COA1b, COA2 };
  Stage stage(int step) const;

  Kind kind_;
  double z_ = 0.03;
  std::vector<int> order_;
  RowMatrix iguana_;  // COA: the dropped iguanas of the second half, and their values
  Vector iguana_f_;
  Vector weight_row_;
};

}  // namespace iaofc::optim
