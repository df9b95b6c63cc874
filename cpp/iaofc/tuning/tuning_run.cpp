#include "iaofc/tuning/tuning_run.hpp"

#include <cstring>
#include <stdexcept>

#include "iaofc/optim/evaluator.hpp"
#include "iaofc/optim/registry.hpp"

namespace iaofc::tuning {

std::uint64_t hash_rows(const optim::MatrixRef& X) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* p, std::size_t n) {
    const unsigned char* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) { h ^= b[i]; h *= 1099511628211ull; }
  };
  const std::int64_t r = X.rows(), c = X.cols();
  mix(&r, sizeof r);
  mix(&c, sizeof c);
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    for (Eigen::Index j = 0; j < X.cols(); ++j) {
      double v = X(i, j);
      if (v == 0.0) v = 0.0;  // +0 and -0 evaluate alike
      mix(&v, sizeof v);
    }
  return h;
}

TuningRun::TuningRun(std::shared_ptr<const optim::Problem> problem, const std::string& method,
                     const optim::Settings& settings, const optim::Options& options)
    : problem_(std::move(problem)) {
  if (!problem_) throw std::invalid_argument("TuningRun: no problem");
  algo_ = optim::make_algorithm(method, problem_->lower(), problem_->upper(), settings, options);
}

void TuningRun::set_log_hashes(bool on) {
  if (!log_.batch_sizes.empty()) throw std::invalid_argument("log_hashes: the run has already started");
  log_hashes_ = on;
}

void TuningRun::set_replay(EvaluationLog log) {
  if (log_.batch_sizes.size() > 0)
    throw std::invalid_argument("resume: the run has already started");
  std::int64_t total = 0;
  for (auto n : log.batch_sizes) {
    if (n < 0) throw std::invalid_argument("resume: checkpoint has a negative batch size");
    total += n;
  }
  if (log.batch_hashes.size() != log.batch_sizes.size() ||
      static_cast<std::int64_t>(log.values.size()) != total)
    throw std::invalid_argument("resume: checkpoint log is inconsistent (sizes, hashes and values "
                                "do not match)");
  replay_ = std::move(log);
  replay_batch_ = replay_value_ = 0;
}

int TuningRun::step(int iterations) {
  const optim::BatchEvaluator evaluate(*problem_);
  const int start = algo_->iterations();
  while (!algo_->done() && algo_->iterations() - start < iterations) {
    optim::MatrixRef X = algo_->ask();
    if (algo_->done()) break;
    const std::uint64_t h = log_hashes_ || replaying() ? hash_rows(X) : 0;
    f_.resize(X.rows());
    if (replaying()) {
      const std::size_t b = replay_batch_;
      if (replay_.batch_sizes[b] != X.rows() || replay_.batch_hashes[b] != h)
        throw std::invalid_argument(
            "resume: batch " + std::to_string(b) + " asked by the optimizer differs from the "
            "checkpoint's; the checkpoint was written by a different configuration or version");
      for (Eigen::Index i = 0; i < X.rows(); ++i) f_[i] = replay_.values[replay_value_ + i];
      replay_value_ += X.rows();
      ++replay_batch_;
    } else {
      // IAO's one-candidate perturbation: evaluate the guessed next batch beside it.
      const bool guess = X.rows() < 2 && evaluate.parallel(X.rows() + algo_->pop_size());
      algo_->speculation().evaluate(*algo_, problem_.get(), X, f_, guess, evaluate);
      evaluated_ += X.rows();
    }
    log_.batch_sizes.push_back(X.rows());
    if (log_hashes_) log_.batch_hashes.push_back(h);
    log_.values.insert(log_.values.end(), f_.data(), f_.data() + f_.size());
    algo_->tell(f_);
  }
  log_.iterations = algo_->iterations();
  return algo_->iterations() - start;
}

}  // namespace iaofc::tuning
