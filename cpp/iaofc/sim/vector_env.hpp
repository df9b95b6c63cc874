// Many navigation episodes stepped together by an external policy (a Gymnasium vector
// environment, a Python policy in run_batch): N environments, each an EpisodeStepper, all
// advanced in one call with OpenMP. Observations, rewards and flags are written into
// caller-owned arrays; nothing is allocated per step.
//
// Determinism: an episode is a function of its episode seed (and its map): the map is drawn
// from the seed unless given, and the seed keys the sensor noise, so results do not depend on
// the number of threads. Environment i, reset with seed s, plays episode seeds s, then
// next_episode_seed(s, 1), next_episode_seed(s, 2), ... for its later episodes.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "iaofc/optim/busy.hpp"
#include "iaofc/sim/episode.hpp"
#include "iaofc/sim/map.hpp"

namespace iaofc::core {
class WorkerPool;
}

namespace iaofc::sim {

// The default reward of a step (docs/gym.md): progress * (d_before - d_after) / d_start
// - time, plus goal on reaching the goal, minus collision on a collision; d is the distance
// from the robot's centre to the goal, d_start its value at the episode's start. With path
// guidance the progress term is progress * (the decrease of the share of the planned path
// left), the observation's DistanceGoal (monotone: never negative).
struct RewardWeights {
  double progress = 10.0;
  double collision = 10.0;
  double time = 0.01;
  double goal = 10.0;
};
// Throws std::invalid_argument naming the first weight that is not finite.
void validate_reward(const RewardWeights& w);

// NextStep: a step after an episode's end resets that environment (its action is ignored,
// reward 0, not terminated or truncated: Gymnasium 1.x's AutoresetMode.NEXT_STEP).
// Disabled: an ended environment stays as it is until reset() (reward 0, flags false).
enum class AutoReset { Disabled, NextStep };

// Observation layout, one row per environment (float32): the three readings DLF, DF, DRF
// (kRayLeft, kRayFront, kRayRight; with the laser, its sectors), AngleGoal, DistanceGoal,
// Turn; then, with include_scan and the laser, every beam's reading / laser range in [0, 1].
constexpr int kObsDim = kNumRays + 3;
// The names of those kObsDim columns, in order (the one definition Python reads).
constexpr const char* kObsNames[kObsDim] = {"DistanceFrontLeft", "DistanceFront", "DistanceFrontRight",
                                            "AngleGoal", "DistanceGoal", "Turn"};
// Writes an observation's row in that layout (row: kObsDim floats; with include_scan and a
// scan, then its beams / scan_range, clipped to [0, 1]).
void observation_row(const Observation& o, float* row, bool include_scan = false, double scan_range = 1.0);
// The command a normalised action (a[0], a[1]) asks for: v = (a0 + 1) / 2 v_max (a0 v_max
// with the drive's reverse), omega = a1 omega_max, each of a0, a1 clipped to [-1, 1] (+-inf
// too; NaN reads 0, docs/gym.md).
Command action_command(const float* a, const RobotConfig& robot);

// Metric columns written for an environment whose episode ended this step.
enum MetricColumn : int {
  kMetricOutcome = 0,  // 0 goal, 1 collision, 2 timeout (Outcome's order)
  kMetricSteps, kMetricTime, kMetricPathLength, kMetricCost, kMetricMinClearance,
  kMetricMeanClearance, kMetricHeadingSmoothness, kMetricOmegaSmoothness, kMetricFinalDistance,
  kNumMetrics
};

// The episode seed of the k-th episode (k >= 1) after a reset with seed s (k = 0 gives s).
std::uint64_t next_episode_seed(std::uint64_t s, std::uint64_t k);
// The map an episode seed draws among num_maps (0 when there is one).
int draw_map(std::uint64_t episode_seed, std::size_t num_maps);

// Output arrays of step(), each with one entry (or row) per environment.
struct StepOutput {
  float* obs = nullptr;            // N x obs_dim()
  double* reward = nullptr;        // N
  bool* terminated = nullptr;      // N: goal or collision this step
  bool* truncated = nullptr;       // N: step limit this step
  bool* ended = nullptr;           // N: terminated or truncated (metrics written)
  bool* reset = nullptr;           // N: autoreset this step (NextStep)
  double* metrics = nullptr;       // N x kNumMetrics (rows of ended environments)
  double* distance = nullptr;      // N: distance to the goal after the step
  double* prev_distance = nullptr; // N: before the step
};

// Fewest environments per thread (smaller batches use fewer threads).
constexpr int kMinEnvsPerThread = 64;

class VectorEnv {
 public:
  // Validates the maps and the options (std::invalid_argument naming maps[k], the option or
  // the weight). threads <= 0: OpenMP's default; at most num_envs / kMinEnvsPerThread are
  // used (at least 1). Results do not depend on threads.
  // include_scan needs options.robot.laser (std::invalid_argument otherwise).
  VectorEnv(std::vector<Map> maps, const EpisodeOptions& options, const RewardWeights& reward,
            int num_envs, AutoReset autoreset, int threads = 0, bool include_scan = false);
  ~VectorEnv();
  VectorEnv(const VectorEnv&) = delete;
  VectorEnv& operator=(const VectorEnv&) = delete;

  int num_envs() const { return static_cast<int>(envs_.size()); }
  std::size_t num_maps() const { return maps_.size(); }
  const Map& map(std::size_t k) const { return maps_[k]; }
  const EpisodeOptions& options() const { return options_; }
  int threads() const { return threads_; }
  int obs_dim() const { return obs_dim_; }

  // Resets the listed environments (ids in [0, N)), writing their observation rows into
  // obs (N x obs_dim()). seeds: one episode seed each, or null for each one's next episode.
  // maps: a map index each (>= 0) or -1 to draw it from the episode seed; null: all drawn.
  // Throws std::invalid_argument on a bad id or map index (before changing anything).
  void reset(const std::int64_t* ids, std::size_t n, const std::uint64_t* seeds,
             const std::int64_t* maps, float* obs);
  // Advances every environment one control period with actions (N x 2, normalised: v =
  // (a0 + 1) / 2 * v_max (a0 * v_max with the drive's reverse), omega = a1 * omega_max, each
  // clipped to [-1, 1], +-inf too; NaN reads 0, the clipped range's midpoint, i.e. a = 0).
  // Allocates nothing; throws only on an internal error
  // (after every block has finished its step).
  void step(const float* actions, const StepOutput& out);
  // The same into the arrays given once to bind_outputs (every pointer non-null; they must
  // outlive the steps): what the Python binding calls, so that a step converts one array.
  void bind_outputs(const StepOutput& out) { bound_ = out; }
  bool outputs_bound() const { return bound_.obs != nullptr; }
  void step(const float* actions) { step(actions, bound_); }

  // State of environment i.
  bool done(int i) const;
  int map_index(int i) const;
  std::uint64_t episode_seed(int i) const;
  Pose pose(int i) const;
  const EpisodeResult& result(int i) const;
  // Every environment's map index and episode seed (arrays of N).
  void episodes(std::int64_t* maps, std::uint64_t* seeds) const;  // the current (or just ended) episode's metrics
  // Per-step traces of every environment's current episode (off by default; from the next
  // reset on).
  void set_tracing(bool on);
  const Trace* trace(int i) const;
  // Held by the Python binding while reset/step run with the GIL released: another thread's
  // use meanwhile is refused with RuntimeError instead of racing (C++: one thread at a time).
  const optim::BusyFlag& busy() const { return busy_; }

 private:
  struct Env;
  void reset_one(int i, std::uint64_t seed, int map, float* obs_row);
  void step_block(int block, const float* actions, const StepOutput& out);
  World& world_for(int block, int map);
  std::vector<Map> maps_;
  EpisodeOptions options_;
  RewardWeights reward_;
  AutoReset autoreset_;
  int threads_ = 1;
  bool include_scan_ = false;
  int obs_dim_ = kObsDim;
  std::vector<std::unique_ptr<Env>> envs_;
  // One World per (block of environments, map), built on first use: the environments of a
  // block are stepped by one thread at a time, and each restores its own time before a step.
  std::vector<std::vector<std::unique_ptr<World>>> worlds_;
  // The step's threads (threads_ - 1 workers and the caller; none for one thread): steps come
  // back to back, so its idle workers spin briefly instead of sleeping at once (core/worker_pool.hpp).
  std::unique_ptr<core::WorkerPool> pool_;
  bool tracing_ = false;
  StepOutput bound_;
  optim::BusyFlag busy_;
  int block_of(int i) const;
  int block_begin(int b) const;  // first environment of block b (b = threads_: N)
};

}  // namespace iaofc::sim
