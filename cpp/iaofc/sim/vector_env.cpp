#include "iaofc/sim/vector_env.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>

#include "iaofc/core/counter_stream.hpp"
#include "iaofc/core/first_error.hpp"
#include "iaofc/core/number_text.hpp"
#include "iaofc/core/threads.hpp"
#include "iaofc/core/worker_pool.hpp"
#include "iaofc/sim/world.hpp"

namespace iaofc::sim {
using core::number_text;
namespace {
constexpr std::uint32_t kPurposeEpisode = 0x45505344;  // "EPSD"
constexpr std::uint32_t kPurposeMap = 0x4d415044;      // "MAPD"

std::uint64_t philox64(std::uint64_t key, std::uint64_t counter, std::uint32_t purpose) {
  core::Philox32Stream s(core::seed_key(key),
                         {{static_cast<std::uint32_t>(counter), static_cast<std::uint32_t>(counter >> 32), purpose, 0}}, 3);
  const std::uint64_t lo = s.bits();
  return (static_cast<std::uint64_t>(s.bits()) << 32) | lo;
}

// Out-of-range actions are clipped (+-inf too); NaN reads 0.
double clip_unit(float a) {
  return std::isnan(a) ? 0.0 : std::clamp(static_cast<double>(a), -1.0, 1.0);
}

void write_metrics(const EpisodeResult& r, double* row) {
  row[kMetricOutcome] = static_cast<double>(static_cast<int>(r.outcome));
  row[kMetricSteps] = r.steps;
  row[kMetricTime] = r.time;
  row[kMetricPathLength] = r.path_length;
  row[kMetricCost] = r.cost;
  row[kMetricMinClearance] = r.min_clearance;
  row[kMetricMeanClearance] = r.mean_clearance;
  row[kMetricHeadingSmoothness] = r.heading_smoothness;
  row[kMetricOmegaSmoothness] = r.omega_smoothness;
  row[kMetricFinalDistance] = r.final_distance;
}
}  // namespace

void observation_row(const Observation& o, float* row, bool include_scan, double scan_range) {
  row[0] = static_cast<float>(o.rays.range[kRayLeft]);
  row[1] = static_cast<float>(o.rays.range[kRayFront]);
  row[2] = static_cast<float>(o.rays.range[kRayRight]);
  row[3] = static_cast<float>(o.angle_goal);
  row[4] = static_cast<float>(o.distance_goal);
  row[5] = static_cast<float>(o.turn);
  if (include_scan && o.scan) {
    const std::vector<double>& r = o.scan->range;
    for (std::size_t k = 0; k < r.size(); ++k)
      row[kObsDim + k] = static_cast<float>(std::clamp(r[k] / scan_range, 0.0, 1.0));
  }
}

Command action_command(const float* a, const RobotConfig& robot) {
  Command cmd;
  // With reverse the whole [-1, 1] spans [-v_max, v_max]; else [0, v_max].
  cmd.v = robot.drive.reverse ? clip_unit(a[0]) * robot.v_max : 0.5 * (clip_unit(a[0]) + 1.0) * robot.v_max;
  cmd.omega = clip_unit(a[1]) * robot.omega_max;
  return cmd;
}

static_assert(static_cast<int>(Outcome::Goal) == 0 && static_cast<int>(Outcome::Collision) == 1 &&
              static_cast<int>(Outcome::Timeout) == 2, "metric outcome codes follow Outcome");

void validate_reward(const RewardWeights& w) {
  const std::pair<const char*, double> items[] = {
      {"progress", w.progress}, {"collision", w.collision}, {"time", w.time}, {"goal", w.goal}};
  for (const auto& [name, v] : items)
    if (!std::isfinite(v))
      throw std::invalid_argument(std::string("reward.") + name + ": must be finite, got " + number_text(v));
}

std::uint64_t next_episode_seed(std::uint64_t s, std::uint64_t k) {
  return k == 0 ? s : philox64(s, k, kPurposeEpisode);
}

int draw_map(std::uint64_t episode_seed, std::size_t num_maps) {
  if (num_maps <= 1) return 0;
  // Multiply-shift of 64 uniform bits: unbiased to 2^-64 / num_maps.
  const unsigned __int128 p = static_cast<unsigned __int128>(philox64(episode_seed, 0, kPurposeMap)) * num_maps;
  return static_cast<int>(p >> 64);
}

// Cache-line aligned: environments of neighbouring blocks (threads) never share a line.
struct alignas(64) VectorEnv::Env {
  EpisodeStepper stepper;
  Trace trace;
  std::uint64_t base_seed = 0;   // the seed of the last seeded reset
  std::uint64_t episode = 0;     // episodes since then
  std::uint64_t seed = 0;        // this episode's seed
  int map = 0;
  double time = 0.0;             // the World's time after this env's last step
  double d_start = 0.0;          // distance to the goal at the start
  double distance = 0.0;         // now
  double remaining = 1.0;        // the last observation's DistanceGoal (path guidance: share of the path left)
  bool started = false;
  bool pending_reset = false;    // ended at the previous step (NextStep)
  bool reported = false;         // the episode's end was reported by a step
};

VectorEnv::VectorEnv(std::vector<Map> maps, const EpisodeOptions& options, const RewardWeights& reward,
                     int num_envs, AutoReset autoreset, int threads, bool include_scan)
    : maps_(std::move(maps)), options_(options), reward_(reward), autoreset_(autoreset), include_scan_(include_scan) {
  if (maps_.empty()) throw std::invalid_argument("maps: need at least one map");
  if (num_envs < 1 || num_envs > (1 << 24))
    throw std::invalid_argument("num_envs: must be in [1, 16777216], got " + std::to_string(num_envs));
  if (threads > core::kMaxThreads)
    throw std::invalid_argument("threads: must be at most " + std::to_string(core::kMaxThreads) + ", got " +
                                std::to_string(threads));
  validate_options(options_);
  validate_reward(reward_);
  const int scan_beams = make_sensor(options_.robot)->scan_beams();
  if (include_scan_ && scan_beams == 0)
    throw std::invalid_argument(std::string("include_scan: needs sensor='laser' or another scan sensor (sensor '") +
                                sensor_kind(options_.robot) + "' writes none)");
  if (include_scan_) obs_dim_ = kObsDim + scan_beams;
  for (std::size_t m = 0; m < maps_.size(); ++m) {
    try {
      validate_map(maps_[m]);
      validate_options(options_, maps_[m]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("maps[" + std::to_string(m) + "]: " + e.what());
    }
  }
  // A thread per kMinEnvsPerThread environments at most: a parallel region per step costs a
  // barrier, which small batches do not repay (and a loaded machine makes far worse).
  threads_ = std::max(1, std::min(threads > 0 ? threads : omp_get_max_threads(), num_envs / kMinEnvsPerThread));
  envs_.resize(static_cast<std::size_t>(num_envs));
  for (auto& e : envs_) e = std::make_unique<Env>();
  worlds_.resize(static_cast<std::size_t>(threads_));
  for (auto& w : worlds_) w.resize(maps_.size());
  if (threads_ > 1) pool_ = std::make_unique<core::WorkerPool>(threads_ - 1);
}

VectorEnv::~VectorEnv() = default;

int VectorEnv::block_of(int i) const {
  return static_cast<int>(static_cast<long long>(i) * threads_ / static_cast<long long>(envs_.size()));
}

int VectorEnv::block_begin(int b) const {
  // The first i with block_of(i) >= b: ceil(b * N / threads).
  const long long N = static_cast<long long>(envs_.size());
  return static_cast<int>((static_cast<long long>(b) * N + threads_ - 1) / threads_);
}

World& VectorEnv::world_for(int block, int map) {
  auto& slot = worlds_[static_cast<std::size_t>(block)][static_cast<std::size_t>(map)];
  if (!slot) slot = std::make_unique<World>(maps_[static_cast<std::size_t>(map)]);
  return *slot;
}

void VectorEnv::reset_one(int i, std::uint64_t seed, int map, float* obs_row) {
  Env& e = *envs_[static_cast<std::size_t>(i)];
  e.seed = seed;
  e.map = map >= 0 ? map : draw_map(seed, maps_.size());
  World& world = world_for(block_of(i), e.map);
  EpisodeOptions o = options_;
  o.seed = seed;
  e.stepper.reset(world, o, tracing_ ? &e.trace : nullptr);
  e.time = world.time();
  const Map& mp = maps_[static_cast<std::size_t>(e.map)];
  e.d_start = norm(mp.goal - mp.start);
  e.distance = e.stepper.goal_distance();
  e.started = true;
  e.pending_reset = e.reported = false;
  const Observation& obs = e.stepper.observe();
  e.remaining = obs.distance_goal;
  observation_row(obs, obs_row, include_scan_, e.stepper.sensor().scan_range());
}

void VectorEnv::reset(const std::int64_t* ids, std::size_t n, const std::uint64_t* seeds, const std::int64_t* maps,
                      float* obs) {
  const long long N = static_cast<long long>(envs_.size());
  for (std::size_t k = 0; k < n; ++k) {
    if (ids[k] < 0 || ids[k] >= N)
      throw std::invalid_argument("indices[" + std::to_string(k) + "]: must be in [0, " + std::to_string(N) +
                                  "), got " + std::to_string(ids[k]));
    if (maps && (maps[k] < -1 || maps[k] >= static_cast<long long>(maps_.size())))
      throw std::invalid_argument("maps[" + std::to_string(k) + "]: must be -1 (draw) or in [0, " +
                                  std::to_string(maps_.size()) + "), got " + std::to_string(maps[k]));
  }
  // The seed of each listed env's episode, decided before any env changes (an id may repeat:
  // the last one wins, as if reset one after the other).
  std::vector<std::uint64_t> episode_seed(n);
  for (std::size_t k = 0; k < n; ++k) {
    Env& e = *envs_[static_cast<std::size_t>(ids[k])];
    if (seeds) {
      e.base_seed = seeds[k];
      e.episode = 0;
    } else if (e.started) {
      ++e.episode;
    }
    episode_seed[k] = next_episode_seed(e.base_seed, e.episode);
  }
  std::vector<int> last(envs_.size(), -1);
  for (std::size_t k = 0; k < n; ++k) last[static_cast<std::size_t>(ids[k])] = static_cast<int>(k);
  core::FirstError error;
  // One thread per block, so that a block's Worlds are used by one thread at a time.
#pragma omp parallel num_threads(threads_)
  {
    const int tid = omp_get_thread_num(), nt = omp_get_num_threads();
    for (std::size_t k = 0; k < n; ++k) {
      const int i = static_cast<int>(ids[k]);
      if (last[static_cast<std::size_t>(i)] != static_cast<int>(k) || block_of(i) % nt != tid) continue;
      error.run([&] {
        reset_one(i, episode_seed[k], maps ? static_cast<int>(maps[k]) : -1,
                  obs + static_cast<std::size_t>(i) * static_cast<std::size_t>(obs_dim_));
      });
    }
  }
  error.rethrow();
}

void VectorEnv::step(const float* actions, const StepOutput& out) {
  core::FirstError error;
  // Block b: a contiguous range of environments and their Worlds, on whichever thread of the
  // pool takes it (one at a time), so results do not depend on the threads.
  auto block_step = [&](int block) { error.run([&] { step_block(block, actions, out); }); };
  if (pool_) {
    pool_->run(threads_, block_step);
  } else {
    block_step(0);  // one thread, one block
  }
  error.rethrow();
}

void VectorEnv::step_block(int block, const float* actions, const StepOutput& out) {
  const RobotConfig& robot = options_.robot;
  for (int i = block_begin(block), end = block_begin(block + 1); i < end; ++i) {
    Env& e = *envs_[static_cast<std::size_t>(i)];
    float* obs_row = out.obs + static_cast<std::size_t>(i) * static_cast<std::size_t>(obs_dim_);
    out.reward[i] = 0.0;
    out.terminated[i] = out.truncated[i] = out.ended[i] = out.reset[i] = false;
    out.prev_distance[i] = out.distance[i] = e.distance;
    if (!e.started) continue;
    if (e.pending_reset && autoreset_ == AutoReset::NextStep) {
      // A World is built here only on an env's first episode on a map (the reset cannot
      // fail: maps and options were validated at construction).
      try {
        ++e.episode;
        reset_one(i, next_episode_seed(e.base_seed, e.episode), -1, obs_row);
      } catch (...) {
        e.pending_reset = true;
        continue;
      }
      out.reset[i] = true;
      out.prev_distance[i] = out.distance[i] = e.distance;
      continue;
    }
    if (e.stepper.done() && e.reported) continue;
    World& world = *worlds_[static_cast<std::size_t>(block)][static_cast<std::size_t>(e.map)];
    world.set_time(e.time);
    const float* a = actions + static_cast<std::size_t>(i) * 2;
    const Command cmd = action_command(a, robot);
    const double before = e.distance;
    // An episode over at its reset (the disc overlaps an obstacle at the start) is
    // reported as a collision by its first step, which does not move.
    e.stepper.step(cmd);
    e.time = world.time();
    e.distance = e.stepper.goal_distance();
    const Observation& obs = e.stepper.observe();
    double r = -reward_.time;
    if (options_.guidance.mode == GuidanceMode::Path)  // progress along the planned path
      r += reward_.progress * (e.remaining - obs.distance_goal);
    else if (e.d_start > 0)
      r += reward_.progress * (before - e.distance) / e.d_start;
    e.remaining = obs.distance_goal;
    observation_row(obs, obs_row, include_scan_, e.stepper.sensor().scan_range());
    if (e.stepper.done()) {
      const EpisodeResult& res = e.stepper.result();
      out.terminated[i] = res.outcome != Outcome::Timeout;
      out.truncated[i] = res.outcome == Outcome::Timeout;
      out.ended[i] = true;
      if (res.outcome == Outcome::Goal) r += reward_.goal;
      if (res.outcome == Outcome::Collision) r -= reward_.collision;
      write_metrics(res, out.metrics + static_cast<std::size_t>(i) * kNumMetrics);
      e.pending_reset = e.reported = true;
    }
    out.reward[i] = r;
    out.prev_distance[i] = before;
    out.distance[i] = e.distance;
  }
}

bool VectorEnv::done(int i) const { return envs_.at(static_cast<std::size_t>(i))->stepper.done(); }
int VectorEnv::map_index(int i) const { return envs_.at(static_cast<std::size_t>(i))->map; }
std::uint64_t VectorEnv::episode_seed(int i) const { return envs_.at(static_cast<std::size_t>(i))->seed; }
Pose VectorEnv::pose(int i) const { return envs_.at(static_cast<std::size_t>(i))->stepper.pose(); }
const EpisodeResult& VectorEnv::result(int i) const {
  return envs_.at(static_cast<std::size_t>(i))->stepper.result();
}
void VectorEnv::episodes(std::int64_t* maps, std::uint64_t* seeds) const {
  for (std::size_t i = 0; i < envs_.size(); ++i) {
    maps[i] = envs_[i]->map;
    seeds[i] = envs_[i]->seed;
  }
}
void VectorEnv::set_tracing(bool on) { tracing_ = on; }
const Trace* VectorEnv::trace(int i) const {
  return tracing_ ? &envs_.at(static_cast<std::size_t>(i))->trace : nullptr;
}

}  // namespace iaofc::sim
