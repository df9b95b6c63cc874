// Algorithm: a population-based minimiser driven by ask/tell.
//
//   while (!algo.done()) { X = algo.ask(); f = evaluate(X); algo.tell(f); }
//
// One iteration consists of one or more steps (e.g. IAO: the AO/spiral update, the
// danger warning, the perturbation of the best); every step asks for a batch of
// candidates. The base class owns what all algorithms share: the box and clipping
// (candidates are clipped before they are handed out, so every candidate is
// evaluated once and inside the box), the evaluation budget, the best-so-far, the
// history (best value after each iteration) and the random streams. The native
// driver (driver.hpp) uses exactly this path, so a Python ask/tell loop reproduces
// it bit for bit.
#pragma once
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "iaofc/optim/busy.hpp"
#include "iaofc/optim/population.hpp"
#include "iaofc/optim/speculation.hpp"
#include "iaofc/optim/stream.hpp"

namespace iaofc::optim {

struct Settings {
  int pop_size = 30;
  int max_iter = 500;
  long long max_evals = -1;  // < 0: no budget
  std::uint64_t seed = 0;
  std::uint64_t run = 0;     // a second key, so many runs of one seed differ
  // Optional seeds of the initial population (M x D, 1 <= M <= pop_size; 0 rows: none).
  // Row i replaces random individual i (clipped to the box); individuals M.. keep their
  // own random streams, so seeding changes nothing else about the run.
  RowMatrix x0;
};

// Largest accepted settings: beyond them a run cannot fit in memory (or time), and
// max_iter + 1 must not overflow an int.
constexpr int kMaxPopSize = 1000000;
constexpr double kMaxPopulationValues = 1e8;  // pop_size x dimension
constexpr int kMaxIter = 1000000000;

class Algorithm {
 public:
  Algorithm(std::string name, const Vector& lower, const Vector& upper, const Settings& s);
  virtual ~Algorithm() = default;
  Algorithm(const Algorithm&) = delete;
  Algorithm& operator=(const Algorithm&) = delete;

  // Candidates to evaluate next (clipped to the box). Empty once done().
  MatrixRef ask();
  // Objective values of the rows last returned by ask() (same length, no NaN).
  void tell(const Eigen::Ref<const Vector>& f);

  bool done() const { return done_; }
  const std::string& name() const { return name_; }
  int dim() const { return D_; }
  int pop_size() const { return N_; }
  int max_iter() const { return T_; }
  int iterations() const { return static_cast<int>(history_.size()); }
  long long nfev() const { return nfev_; }
  bool budget_exhausted() const { return budget_hit_; }
  const Vector& best_x() const { return best_x_; }
  double best_f() const { return best_f_; }
  const std::vector<double>& history() const { return history_; }
  const Population& population() const { return pop_; }
  const Vector& lower() const { return lb_; }
  const Vector& upper() const { return ub_; }
  // Right after ask(): the candidates the next step will ask for if the values of the rows
  // just asked replace nothing (clipped, as ask() would return them), when the algorithm
  // can tell them and they are likely to be right (IAO: its perturbation of the best, which
  // seldom succeeds). A driver with idle threads evaluates them together with the asked
  // rows and keeps their values for the next ask() if it returns exactly these rows
  // (optim/speculation.hpp); results never change. False: no guess. Changes nothing.
  bool guess_next(RowMatrix& next);
  // Number of tell() calls so far.
  long long tells() const { return tells_; }
  // The native driver's guessed batch and its values, kept across its calls (run_iterations
  // is called for a few iterations at a time).
  Speculation& speculation() { return speculation_; }
  // Held by the Python binding while Algorithm.run drives it with the GIL released.
  const BusyFlag& busy() const { return busy_; }

 protected:
  // Fill cand with the candidates of `step` of iteration t_ (1-based); always
  // resize it (it still holds this step's previous batch, to avoid reallocating).
  // Zero rows is allowed.
  virtual void propose(int step, RowMatrix& cand) = 0;
  // Take the values of the candidates of `step` (unevaluated rows, when the budget
  // runs out, hold +inf). Return true if the iteration has a further step.
  virtual bool accept(int step, const RowMatrix& cand, const Vector& f) = 0;
  // Called once the initial population is evaluated (pop_ is set).
  virtual void start() {}
  // For guess_next: fill next with the unclipped candidates the step after `step` would
  // propose if `step`'s candidates replace nothing; false (the default) if there is no
  // good guess. Must not change anything that propose/accept read later.
  virtual bool propose_if_unchanged(int /*step*/, RowMatrix& /*next*/) { return false; }

  // The random stream of `individual` for `purpose` at the current iteration.
  Stream stream(std::uint64_t individual, std::uint64_t purpose) const {
    return Stream(seed_, run_, static_cast<std::uint64_t>(t_), individual, purpose);
  }
  Stream iteration_stream(std::uint64_t purpose) const {
    return stream(Stream::kNoIndividual, purpose);
  }
  // Into the box; a NaN (an update that overflowed) becomes the box's middle, so that no
  // non-finite x ever reaches the objective.
  double clip(int j, double v) const {
    return v < lb_[j] ? lb_[j] : (v > ub_[j] ? ub_[j] : (v == v ? v : lb_[j] + 0.5 * (ub_[j] - lb_[j])));
  }

  Vector lb_, ub_;
  int D_, N_, T_;
  int t_ = 0;  // current iteration, 1..T (0 while the initial population is evaluated)
  Population pop_;

 private:
  std::string name_;
  std::uint64_t seed_, run_;
  long long max_evals_;
  long long nfev_ = 0;
  int step_ = 0;
  bool asked_ = false, done_ = false, budget_hit_ = false;
  long long asked_rows_ = 0;
  long long tells_ = 0;
  Speculation speculation_;
  std::deque<RowMatrix> cands_;  // deque: growing keeps references valid
  std::deque<Vector> fbufs_;
  RowMatrix* cand_ = nullptr;
  Vector* fbuf_ = nullptr;
  RowMatrix x0_;
  Vector best_x_;
  double best_f_;
  std::vector<double> history_;
  BusyFlag busy_;

  void prepare_step();
  void clip_rows(RowMatrix& X) const;  // clip() on every entry
  void select_buffers();
  void finish_iteration();
};

// Algorithm::clip() on every entry of X (its columns the box's dimensions): into [lb, ub], a NaN to
// the middle (on two or four values at a time, the same values).
void clip_rows_to_box(RowMatrix& X, const Vector& lb, const Vector& ub);

}  // namespace iaofc::optim
