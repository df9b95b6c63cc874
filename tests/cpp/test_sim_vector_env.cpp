#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <limits>
#include <thread>
#include <memory>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "iaofc/core/worker_pool.hpp"
#include "iaofc/sim/episode.hpp"
#include "iaofc/sim/vector_env.hpp"
#include "sim_test_controllers.hpp"

using namespace iaofc::sim;

namespace {
using test::Constant;

Map two_obstacles() {
  Map m;
  m.name = "two";
  m.obstacles.push_back(Shape::circle({150, 170}, 30));
  m.obstacles.push_back(Shape::rect({300, 260}, 60, 60, 20));
  return m;
}
Map with_car() {
  Map m = two_obstacles();
  DynamicObstacle car;
  car.shape = Shape::rect({400, 120}, 40, 20, 0);
  car.velocity = {-20, 0};
  m.dynamic.push_back(car);
  return m;
}

struct Buffers {
  explicit Buffers(int n)
      : obs(n * kObsDim), reward(n), metrics(n * kNumMetrics), distance(n), prev(n), flags(new bool[5 * static_cast<std::size_t>(n)]()) {}
  std::vector<float> obs;
  std::vector<double> reward, metrics, distance, prev;
  std::unique_ptr<bool[]> flags;
  StepOutput out(int n) {
    bool* f = flags.get();
    return {obs.data(), reward.data(), f, f + n, f + 2 * n, f + 3 * n, metrics.data(), distance.data(), prev.data()};
  }
  bool ended(int i, int n) const { return flags[static_cast<std::size_t>(2 * n + i)]; }
};
}  // namespace

TEST_CASE("vector env episodes equal run_episode with the same commands, for any number of threads") {
  const std::vector<Map> maps{two_obstacles(), with_car()};
  EpisodeOptions o;
  o.noise.sigma = 0.05;
  o.max_steps = 300;
  const int n = 3 * kMinEnvsPerThread;  // enough for 3 threads
  // Per env: a constant normalised action, and its command in units.
  std::vector<float> actions(2 * n);
  for (int i = 0; i < n; ++i) {
    actions[2 * i] = 0.2f + 0.1f * static_cast<float>(i % 8);
    actions[2 * i + 1] = -0.05f * static_cast<float>(i % 11);
  }
  std::vector<std::vector<double>> per_threads;
  for (int threads : {1, 2, 3}) {
    VectorEnv env(maps, o, RewardWeights{}, n, AutoReset::Disabled, threads);
    CHECK(env.threads() == threads);
    Buffers b(n);
    std::vector<std::int64_t> ids(n), mp(n);
    std::vector<std::uint64_t> seeds(n);
    for (int i = 0; i < n; ++i) {
      ids[i] = i;
      mp[i] = i % 2;
      seeds[i] = 7 + static_cast<std::uint64_t>(i / 2);
    }
    env.reset(ids.data(), n, seeds.data(), mp.data(), b.obs.data());
    for (int k = 0; k < 400; ++k) env.step(actions.data(), b.out(n));
    std::vector<double> all;
    for (int i = 0; i < n; ++i) {
      REQUIRE(env.done(i));
      const EpisodeResult& r = env.result(i);
      World w(maps[static_cast<std::size_t>(mp[i])]);
      Constant c(0.5 * (actions[2 * i] + 1.0) * o.robot.v_max, actions[2 * i + 1] * o.robot.omega_max);
      EpisodeOptions oi = o;
      oi.seed = seeds[static_cast<std::size_t>(i)];
      const EpisodeResult ref = run_episode(w, c, oi);
      CHECK(r.outcome == ref.outcome);
      CHECK(r.steps == ref.steps);
      CHECK(r.path_length == ref.path_length);
      CHECK(r.cost == ref.cost);
      CHECK(r.min_clearance == ref.min_clearance);
      all.insert(all.end(), {r.cost, r.path_length, static_cast<double>(r.steps)});
    }
    per_threads.push_back(all);
  }
  CHECK(per_threads[0] == per_threads[1]);
  CHECK(per_threads[0] == per_threads[2]);
}

TEST_CASE("next-step autoreset, episode seeds and map draws") {
  EpisodeOptions o;
  o.max_steps = 3;
  VectorEnv env({two_obstacles(), with_car(), two_obstacles()}, o, RewardWeights{}, 2, AutoReset::NextStep, 2);
  CHECK(env.threads() == 1);  // 2 environments: one thread
  Buffers b(2);
  std::vector<std::int64_t> ids{0, 1};
  std::vector<std::uint64_t> seeds{5, 6};
  env.reset(ids.data(), 2, seeds.data(), nullptr, b.obs.data());
  CHECK(env.map_index(0) == draw_map(5, 3));
  CHECK(env.map_index(1) == draw_map(6, 3));
  std::vector<float> a{1, 0, 1, 0};
  for (int k = 0; k < 3; ++k) env.step(a.data(), b.out(2));
  CHECK(b.ended(0, 2));
  CHECK(b.metrics[kMetricOutcome] == 2.0);  // timeout
  CHECK(b.metrics[kMetricSteps] == 3.0);
  env.step(a.data(), b.out(2));  // the autoreset step
  CHECK_FALSE(b.ended(0, 2));
  CHECK(b.reward[0] == 0.0);
  CHECK(env.episode_seed(0) == next_episode_seed(5, 1));
  CHECK(env.map_index(0) == draw_map(next_episode_seed(5, 1), 3));
  CHECK(next_episode_seed(5, 0) == 5);
  CHECK(next_episode_seed(5, 1) != next_episode_seed(5, 2));
  // Bad ids and map indices are refused before anything changes.
  std::vector<std::int64_t> bad{2};
  CHECK_THROWS_AS(env.reset(bad.data(), 1, nullptr, nullptr, b.obs.data()), std::invalid_argument);
  std::vector<std::int64_t> bad_map{3};
  CHECK_THROWS_AS(env.reset(ids.data(), 1, nullptr, bad_map.data(), b.obs.data()), std::invalid_argument);
  CHECK_THROWS_AS(VectorEnv({}, o, RewardWeights{}, 1, AutoReset::NextStep), std::invalid_argument);
  RewardWeights w;
  w.time = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH_AS(VectorEnv({two_obstacles()}, o, w, 1, AutoReset::NextStep), doctest::Contains("reward.time"),
                       std::invalid_argument);
}

TEST_CASE("core: WorkerPool runs every task exactly once per call, with spinning and sleeping workers") {
  for (const double spin_us : {0.0, 200.0}) {
    for (int workers = 1; workers <= 3; ++workers) {
      iaofc::core::WorkerPool pool(workers, spin_us);
      CHECK(pool.workers() == workers);
      std::vector<std::atomic<int>> hits(7);
      std::atomic<long long> sum{0};
      for (int call = 0; call < 3000; ++call) {
        const int n = 1 + call % 7;
        for (auto& h : hits) h.store(0);
        pool.run(n, [&](int i) {
          hits[static_cast<std::size_t>(i)].fetch_add(1);
          sum.fetch_add(i + call);
        });
        // run returns only when every task is done: each index once, none beyond n.
        for (int i = 0; i < 7; ++i) REQUIRE(hits[static_cast<std::size_t>(i)].load() == (i < n ? 1 : 0));
      }
      long long want = 0;
      for (int call = 0; call < 3000; ++call)
        for (int i = 0; i < 1 + call % 7; ++i) want += i + call;
      CHECK(sum.load() == want);
    }
  }
}

TEST_CASE("core: WorkerPool's caller finishes the work when the workers are asleep or slow") {
  // Workers that sleep at once (spin 0) and a call right after: the caller claims what they
  // have not started, so the call completes whatever the workers do; a slow task on one thread
  // does not stop the others from taking the rest.
  iaofc::core::WorkerPool pool(1, 0.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the worker is asleep by now
  std::vector<int> out(64, 0);
  pool.run(64, [&](int i) {
    if (i == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    out[static_cast<std::size_t>(i)] = i * i;
  });
  for (int i = 0; i < 64; ++i) CHECK(out[static_cast<std::size_t>(i)] == i * i);
  pool.run(0, [&](int) { FAIL("no task for n = 0"); });
}
