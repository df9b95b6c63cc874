// NavigationProblem: an optim::Problem whose objective is how well a controller drives.
// A candidate vector is decoded by a ParameterSpace into a FuzzySystem, which drives the
// robot through every (map, seed) episode; the objective is the mean episode cost
// (docs/sim.md#cost) over those episodes.
//
// evaluate_batch parallelises itself (a WorkerPool over the candidates' episodes, dynamic
// schedule for balance); each lane of the pool owns a workspace made once in the constructor:
// the FuzzySystem it decodes into, and one World per map. Each episode's cost depends only
// on its candidate row, map and seed, and the per-candidate mean is summed in a fixed
// order, so values are bit-identical for any number of threads.
#pragma once
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "iaofc/core/worker_pool.hpp"
#include "iaofc/optim/problem.hpp"
#include "iaofc/sim/episode.hpp"
#include "iaofc/sim/fuzzy_controller.hpp"
#include "iaofc/sim/map.hpp"
#include "iaofc/tuning/parameter_space.hpp"

namespace iaofc::tuning {

struct NavigationOptions {
  sim::EpisodeOptions episode;   // robot, noise, tolerance, timeout (seed is replaced per episode)
  std::vector<std::uint64_t> seeds{0};  // episode (sensor-noise) seeds run on every map
  sim::SpeedLaw speed;
  bool type1 = false;            // drive with the decoded system made type-1 (lag 0, scale 1)
  int threads = 0;               // <= 0: OpenMP's default
};

// Where a problem's threads spent the batches, summed over every batch since it was made (or
// reset_lane_use): the batches' wall time and, per lane, the time inside episodes (wall clock,
// so time the machine took the core away counts as busy). busy_fraction() = the lanes' sum over
// threads x the batches' time: what the pool's schedule and overhead leave of the threads
// (a one-candidate batch keeps one lane busy, so it counts as half busy on two threads).
struct LaneUse {
  long long batches = 0;
  double batch_seconds = 0.0;
  std::vector<double> lane_seconds;  // one per thread
  double busy_fraction() const;
};

class NavigationProblem : public optim::Problem {
 public:
  // Validates the maps (std::invalid_argument "maps[i]: ...") and options; builds the
  // per-thread workspaces (Worlds per map) once.
  NavigationProblem(std::shared_ptr<const ParameterSpace> space, std::vector<sim::Map> maps,
                    NavigationOptions options = {});
  ~NavigationProblem() override;

  int dim() const override { return space_->dim(); }
  const optim::Vector& lower() const override { return space_->lower(); }
  const optim::Vector& upper() const override { return space_->upper(); }
  void evaluate_batch(const optim::MatrixRef& X, optim::VectorRef f) const override;
  bool parallelises_batch() const override { return true; }
  int batch_threads() const override { return threads_; }
  std::string name() const override { return "navigation"; }

  // Every episode of every row: results[row * episodes_per_candidate() + map * seeds + seed].
  std::vector<sim::EpisodeResult> episodes(const optim::MatrixRef& X) const;
  int episodes_per_candidate() const { return static_cast<int>(maps_.size() * options_.seeds.size()); }
  const ParameterSpace& space() const { return *space_; }
  const std::vector<sim::Map>& maps() const { return maps_; }
  const NavigationOptions& options() const { return options_; }
  int threads() const { return threads_; }
  // A copy, taken between batches (waits for one that is running).
  LaneUse lane_use() const;
  void reset_lane_use();

 private:
  struct Workspace;
  void run(const optim::MatrixRef& X, std::vector<sim::EpisodeResult>& out) const;

  std::shared_ptr<const ParameterSpace> space_;
  std::vector<sim::Map> maps_;
  NavigationOptions options_;
  int threads_ = 1;
  mutable std::vector<std::unique_ptr<Workspace>> workspaces_;  // one per thread (lane)
  mutable std::unique_ptr<core::WorkerPool> pool_;                // threads_ - 1 workers
  mutable std::vector<sim::EpisodeResult> results_;             // reused across batches
  mutable LaneUse use_;                                         // under mutex_
  mutable std::mutex mutex_;  // one batch at a time (workspaces are shared by batches)
};

}  // namespace iaofc::tuning
