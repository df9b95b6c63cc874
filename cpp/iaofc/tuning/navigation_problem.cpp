#include "iaofc/tuning/navigation_problem.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <numeric>
#include <functional>
#include <stdexcept>

#include "iaofc/core/first_error.hpp"
#include "iaofc/core/interrupt.hpp"
#include "iaofc/core/threads.hpp"
#include "iaofc/sim/world.hpp"

namespace iaofc::tuning {

struct NavigationProblem::Workspace {
  // The base system (type-1 with options.type1); each candidate is decoded straight into
  // the controller's own system, so no system is copied per candidate.
  std::optional<sim::FuzzyController> controller;
  std::vector<std::unique_ptr<sim::World>> worlds;  // one per map
  long candidate = -1;                            // row the controller holds
};

NavigationProblem::NavigationProblem(std::shared_ptr<const ParameterSpace> space,
                                     std::vector<sim::Map> maps, NavigationOptions options)
    : space_(std::move(space)), maps_(std::move(maps)), options_(std::move(options)) {
  if (!space_) throw std::invalid_argument("NavigationProblem: no parameter space");
  if (maps_.empty()) throw std::invalid_argument("maps: give at least one map");
  if (options_.seeds.empty()) throw std::invalid_argument("seeds: give at least one episode seed");
  for (std::size_t i = 0; i < maps_.size(); ++i) {
    try {
      sim::validate_map(maps_[i]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("maps[" + std::to_string(i) + "] ('" + maps_[i].name + "'): " + e.what());
    }
  }
  for (std::size_t i = 0; i < maps_.size(); ++i) {
    try {
      sim::validate_options(options_.episode, maps_[i]);  // including the sub-step bound
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("maps[" + std::to_string(i) + "] ('" + maps_[i].name + "'): " + e.what());
    }
  }
  // libgomp ends the process when it cannot create a team's threads; each thread also holds a
  // World per map.
  if (options_.threads > core::kMaxThreads)
    throw std::invalid_argument("threads: must be at most " + std::to_string(core::kMaxThreads) +
                                ", got " + std::to_string(options_.threads));
  // The base controller must be drivable (six inputs, one output) before any thread starts.
  const sim::FuzzyController probe(space_->base(), options_.speed);
  threads_ = options_.threads > 0 ? options_.threads : omp_get_max_threads();
  workspaces_.resize(threads_);
  for (auto& w : workspaces_) {
    w = std::make_unique<Workspace>();
    if (options_.type1)
      w->controller.emplace(sim::FuzzyController::type1(space_->base(), options_.speed));
    else
      w->controller.emplace(space_->base(), options_.speed);
    for (const auto& m : maps_) w->worlds.push_back(std::make_unique<sim::World>(m));
  }
  if (threads_ > 1) pool_ = std::make_unique<core::WorkerPool>(threads_ - 1);
  use_.lane_seconds.assign(threads_, 0.0);
}

double LaneUse::busy_fraction() const {
  const double lanes = static_cast<double>(lane_seconds.size());
  if (batch_seconds <= 0.0 || lanes == 0.0) return 0.0;
  return std::accumulate(lane_seconds.begin(), lane_seconds.end(), 0.0) / (lanes * batch_seconds);
}

LaneUse NavigationProblem::lane_use() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return use_;
}

void NavigationProblem::reset_lane_use() {
  std::lock_guard<std::mutex> lock(mutex_);
  use_ = LaneUse{};
  use_.lane_seconds.assign(threads_, 0.0);
}

NavigationProblem::~NavigationProblem() = default;

void NavigationProblem::run(const optim::MatrixRef& X, std::vector<sim::EpisodeResult>& out) const {
  if (X.cols() != dim())
    throw std::invalid_argument("candidates have " + std::to_string(X.cols()) + " columns, expected " +
                                std::to_string(dim()));
  const long per = episodes_per_candidate();
  const long n_seeds = static_cast<long>(options_.seeds.size());
  const long jobs = static_cast<long>(X.rows()) * per;
  out.resize(jobs);
  for (auto& w : workspaces_) w->candidate = -1;
  core::FirstError errors;  // nothing may leave a worker's task
  // Lane k runs with workspace k and takes the next job until none is left (dynamic
  // schedule: episodes differ in length by up to 60x). The pool's caller runs lanes too, so
  // a batch never waits for a sleeping worker to wake, and no region is forked and joined per
  // batch (IAO asks for three batches an iteration).
  // Episodes poll the caller's interrupt (if any) every few steps; the calling thread, out of
  // jobs, keeps polling it while the other lanes finish theirs.
  core::Interrupt* const interrupt = core::Interrupt::current();
  const std::function<void()> poll =
      interrupt ? std::function<void()>([interrupt] { interrupt->poll(); }) : std::function<void()>();
  std::atomic<long> next{0}, finished{0};
  using Clock = std::chrono::steady_clock;
  const Clock::time_point batch_start = Clock::now();
  auto lane = [&](int k) {
    Workspace& w = *workspaces_[k];
    sim::EpisodeOptions eo = options_.episode;
    Clock::duration busy{0};
    for (long j; (j = next.fetch_add(1)) < jobs; finished.fetch_add(1)) {
      if (errors.failed()) continue;
      const Clock::time_point t0 = Clock::now();
      errors.run([&] {
        const long row = j / per, e = j % per;
        if (w.candidate != row) {
          w.candidate = -1;  // a decode that throws leaves the controller half-changed
          w.controller->update_system(
              [&](fuzzy::FuzzySystem& sys) { space_->decode_into(X.row(row).data(), sys); });
          w.candidate = row;
        }
        const long map = e / n_seeds, seed = e % n_seeds;
        eo.seed = options_.seeds[seed];
        out[j] = sim::run_episode(*w.worlds[map], *w.controller, eo, nullptr, poll);
      });
      busy += Clock::now() - t0;
    }
    use_.lane_seconds[k] += std::chrono::duration<double>(busy).count();  // lane k: one thread a batch
    if (interrupt && interrupt->on_owner())
      errors.run([&] { interrupt->poll_until([&] { return finished.load() == jobs || errors.failed(); }); });
  };
  // No more lanes than jobs: the one-candidate batches run on the caller alone.
  const int lanes = static_cast<int>(std::min<long>(threads_, jobs));
  if (lanes > 1 && pool_)
    pool_->run(lanes, lane);
  else
    lane(0);
  ++use_.batches;
  use_.batch_seconds += std::chrono::duration<double>(Clock::now() - batch_start).count();
  errors.rethrow();
}

void NavigationProblem::evaluate_batch(const optim::MatrixRef& X, optim::VectorRef f) const {
  std::lock_guard<std::mutex> lock(mutex_);
  run(X, results_);
  const long per = episodes_per_candidate();
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    double s = 0.0;  // fixed summation order: thread-count independent
    for (long e = 0; e < per; ++e) s += results_[i * per + e].cost;
    f[i] = s / static_cast<double>(per);
  }
}

std::vector<sim::EpisodeResult> NavigationProblem::episodes(const optim::MatrixRef& X) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<sim::EpisodeResult> out;
  run(X, out);
  return out;
}

}  // namespace iaofc::tuning
