// AO, the Aquila Optimizer (Abualigah et al. 2021), and IAO, the paper's improved
// AO (Section III.B, Algorithm 1), with its single-component ablations.
//
// AO (docs/optim.md, shared spec "optimizers"): per iteration every agent makes one
// candidate - Eq. 16 or Eq. 18 (probability 0.5 each) while t <= 2T/3, Eq. 19 or
// Eq. 20 afterwards - and keeps it if better (greedy). X_best is the best so far and
// X_M the population mean at the start of the iteration (a batch reading of the
// reference code, which updates agents one by one). QF, G1 (Eq. 20) are drawn once
// per iteration as in the authors' AO.m. Option `variant`:
//   "reference" (default): Eq. 16 uses (m - X_best) rand with m the mean of agent
//     i's own coordinates, Levy scale s = 1, spiral r1 = 10, U = 0.0265 (AO.m);
//   "equations": Eq. 16 as printed (X_M - X_best rand), s = 0.01, r1 ~ U[1, 20] per
//     use, U = 0.00565.
// Unlike AO.m, candidates are clipped before evaluation and evaluated once.
//
// IAO = AO base (same variant) + (a) the WOA spiral (Eq. 25) replacing Eq. 20,
// (b) the SSA danger warning (Eq. 26) on a random fraction `sd` of the agents, and
// (c) OBL (Eqs. 21-22, box or dynamic bounds) or Cauchy (Eq. 23) perturbation of the
// best, chosen with Ps = theta - exp((1 - t/T)^20) (our reading of Eq. 24). Each
// part is greedy. The ablations switch on one part at a time.
#pragma once
#include "iaofc/optim/algorithm.hpp"
#include "iaofc/optim/options.hpp"

namespace iaofc::optim {

// x^(1/3) for x > 0, to about 1 ulp (faster than std::cbrt; used for |v|^(2/3)).
double cbrt_positive(double x);
// x[k] = cbrt_positive(x[k]) for k < n (the same values, several at a time).
void cbrt_positive_n(double* x, int n);

// sigma of Mantegna's Levy step for beta (AO: beta = 1.5).
double levy_sigma(double beta);

class AquilaFamily : public Algorithm {
 public:
  struct Parts {
    bool spiral = false, danger = false, perturb = false;
  };
  AquilaFamily(const std::string& name, const Vector& lower, const Vector& upper,
               const Settings& s, const Options& options, Parts parts);
  static std::vector<OptionSpec> ao_options();
  static std::vector<OptionSpec> iao_options();

 protected:
  void propose(int step, RowMatrix& cand) override;
  bool accept(int step, const RowMatrix& cand, const Vector& f) override;
  bool propose_if_unchanged(int step, RowMatrix& next) override;

 private:
  enum class Stage { Main, Danger, Perturb };
  Stage stage(int step) const;
  void propose_main(RowMatrix& cand);
  void propose_main_avx2(RowMatrix& cand);  // propose_main_body built for AVX2 (x86-64 GCC/Clang)
  void propose_main_body(RowMatrix& cand);
  void propose_danger(RowMatrix& cand);
  void propose_perturb(RowMatrix& cand);

  Parts parts_;
  bool reference_;
  double sd_ = 0.2, theta_ = 1.05, alpha_ = 0.1, delta_ = 0.1;
  bool obl_dynamic_ = false;
  double levy_scale_, sigma_;
  std::vector<int> scouts_;
  Vector mean_, spiral_x_, spiral_y_, spiral_sin_, spiral_cos_, levy_, levy_u_, levy_n_;
  int perturb_target_ = 0;
  int last_perturb_success_ = -1000000;  // iteration; only steers guess_next
  // The main step proposed for guess_next, kept with what it read (the iteration, the
  // population's positions, the best): the next main step reuses it when all three are still
  // the same bit for bit (propose_main reads nothing else that changes), instead of proposing
  // the same rows again on the calling thread.
  int guess_t_ = -1;
  RowMatrix guess_rows_, guess_X_;
  Vector guess_best_;
  bool guess_still_valid() const;
};

}  // namespace iaofc::optim
