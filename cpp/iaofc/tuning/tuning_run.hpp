// TuningRun: one optimizer run on a (navigation) problem, advanced in chunks of
// iterations so Python can show progress, handle Ctrl-C and write checkpoints between
// chunks. The optimizer has no state export, so a checkpoint is the run's evaluation
// log (every batch's objective values, with a hash of the batch): resuming makes a fresh
// algorithm with the same seed and replays the log - the algorithm asks for exactly the
// same batches, gets the logged values without running a single episode, and continues
// from where the log ends, bit for bit as if never interrupted.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "iaofc/optim/algorithm.hpp"
#include "iaofc/optim/options.hpp"
#include "iaofc/optim/problem.hpp"

namespace iaofc::tuning {

// Everything needed to continue a run: per batch its size, a hash of its rows, its values.
struct EvaluationLog {
  std::vector<std::int64_t> batch_sizes;
  std::vector<std::uint64_t> batch_hashes;
  std::vector<double> values;  // all batches, concatenated
  int iterations = 0;          // completed iterations when the log was taken
};

// FNV-1a over the bytes of the rows: identifies a batch exactly (bitwise).
std::uint64_t hash_rows(const optim::MatrixRef& X);

class TuningRun {
 public:
  // problem must outlive the run. Throws std::invalid_argument for an unknown method/option.
  TuningRun(std::shared_ptr<const optim::Problem> problem, const std::string& method,
            const optim::Settings& settings, const optim::Options& options);

  // Whether the log keeps each batch's hash (on by default): a checkpoint needs them; a run
  // that is never checkpointed may switch them off (before the first step), which saves the
  // hashing (a byte-serial FNV-1a, about 1% of a tuning run, all of it on the calling thread).
  // Off, log().batch_hashes stays empty; a replay still checks its batches' hashes.
  void set_log_hashes(bool on);
  bool log_hashes() const { return log_hashes_; }

  // Feed a previous run's log (before the first step): those batches are not evaluated.
  // Throws std::invalid_argument at the first batch that does not match (different
  // configuration or seed); nothing is evaluated wrongly.
  void set_replay(EvaluationLog log);

  // Advance up to `iterations` iterations; returns how many were completed.
  int step(int iterations);

  bool done() const { return algo_->done(); }
  int iterations() const { return algo_->iterations(); }
  int max_iter() const { return algo_->max_iter(); }
  long long nfev() const { return algo_->nfev(); }
  // Episodes actually run (nfev minus the replayed evaluations).
  long long evaluated() const { return evaluated_; }
  const optim::Vector& best_x() const { return algo_->best_x(); }
  double best_f() const { return algo_->best_f(); }
  const std::vector<double>& history() const { return algo_->history(); }
  const optim::Algorithm& algorithm() const { return *algo_; }
  const EvaluationLog& log() const { return log_; }
  // True while batches of the replay log remain to be consumed.
  bool replaying() const { return replay_batch_ < replay_.batch_sizes.size(); }
  // Held by the Python binding while step() runs with the GIL released: any other use from
  // Python meanwhile is refused with RuntimeError instead of racing. (C++: one thread at a time.)
  const optim::BusyFlag& busy() const { return busy_; }

 private:
  std::shared_ptr<const optim::Problem> problem_;
  std::unique_ptr<optim::Algorithm> algo_;
  EvaluationLog log_, replay_;
  std::size_t replay_batch_ = 0, replay_value_ = 0;
  long long evaluated_ = 0;
  bool log_hashes_ = true;
  optim::Vector f_;
  optim::BusyFlag busy_;
};

}  // namespace iaofc::tuning
