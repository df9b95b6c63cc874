// NavigationProblem and TuningRun: the cost equals the simulator's own episodes, values do
// not depend on the number of threads, and a replayed log continues bit for bit.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "iaofc/fuzzy/presets.hpp"
#include "iaofc/sim/episode.hpp"
#include "iaofc/sim/fuzzy_controller.hpp"
#include "iaofc/sim/random_map.hpp"
#include "iaofc/sim/world.hpp"
#include "iaofc/tuning/navigation_problem.hpp"
#include "iaofc/tuning/tuning_run.hpp"

using namespace iaofc;

namespace {
sim::Map two_boxes() {
  sim::Map m;
  m.name = "two-boxes";
  m.obstacles.push_back(sim::Shape::rect({150, 150}, 60, 60));
  m.obstacles.push_back(sim::Shape::circle({320, 300}, 40));
  return m;
}

std::shared_ptr<const tuning::ParameterSpace> space1() {
  return std::make_shared<const tuning::ParameterSpace>(fuzzy::paper_controller(1));
}

optim::RowMatrix population(const tuning::ParameterSpace& s, int n, unsigned seed) {
  optim::RowMatrix X(n, s.dim());
  std::uint64_t state = seed * 2654435761u + 1;
  const auto x0 = s.encode(s.base());
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < s.dim(); ++j) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      const double u = static_cast<double>(state >> 11) / 9007199254740992.0;
      // Row 0 is the base controller, the others perturbed around it.
      X(i, j) = i == 0 ? x0[j] : x0[j] + 0.2 * (u - 0.5) * (s.upper()[j] - s.lower()[j]);
    }
  return X;
}
}  // namespace

TEST_CASE("NavigationProblem cost = mean of the simulator's episode costs") {
  auto space = space1();
  std::vector<sim::Map> maps{two_boxes(), sim::random_map(5)};
  tuning::NavigationOptions o;
  o.seeds = {0, 1};
  o.episode.noise.sigma = 0.02;
  o.episode.clearance = false;
  tuning::NavigationProblem p(space, maps, o);
  const optim::RowMatrix X = population(*space, 3, 1);
  optim::Vector f(3);
  p.evaluate_batch(X, f);
  for (int i = 0; i < 3; ++i) {
    sim::FuzzyController c(space->decode(X.row(i).data()));
    double sum = 0.0;
    for (const auto& m : maps) {
      sim::World w(m);
      for (auto seed : o.seeds) {
        sim::EpisodeOptions eo = o.episode;
        eo.seed = seed;
        const auto r = sim::run_episode(w, c, eo);
        CHECK(r.cost == doctest::Approx(sim::episode_cost(r, m, eo.robot)));
        sum += r.cost;
      }
    }
    CHECK(f[i] == sum / 4.0);
  }
  // The base (Table 1) controller reaches the goal on the simple map: a success costs < 10.
  const auto ep = p.episodes(X.topRows(1));
  REQUIRE(ep.size() == 4);
  CHECK(ep[0].outcome == sim::Outcome::Goal);
  CHECK(ep[0].cost < 10.0);
}

TEST_CASE("NavigationProblem values are bit-identical for 1 and 2 threads") {
  auto space = space1();
  std::vector<sim::Map> maps{two_boxes()};
  tuning::NavigationOptions o1, o2;
  o1.threads = 1;
  o2.threads = 2;
  o1.seeds = o2.seeds = {3, 4};
  o1.episode.noise.sigma = o2.episode.noise.sigma = 0.05;
  tuning::NavigationProblem p1(space, maps, o1), p2(space, maps, o2);
  const optim::RowMatrix X = population(*space, 7, 2);
  optim::Vector f1(7), f2(7), f3(7);
  p1.evaluate_batch(X, f1);
  p2.evaluate_batch(X, f2);
  p2.evaluate_batch(X, f3);  // workspaces reused: same again
  for (int i = 0; i < 7; ++i) {
    CHECK(f1[i] == f2[i]);
    CHECK(f2[i] == f3[i]);
  }
}

TEST_CASE("TuningRun: replaying a log continues exactly like an uninterrupted run") {
  auto space = space1();
  tuning::NavigationOptions o;
  auto prob = std::make_shared<tuning::NavigationProblem>(space, std::vector<sim::Map>{two_boxes()}, o);
  optim::Settings s;
  s.pop_size = 6;
  s.max_iter = 4;
  s.seed = 9;
  tuning::TuningRun full(prob, "IAO", s, {});
  full.step(100);
  CHECK(full.done());
  CHECK(full.iterations() == 4);
  CHECK(full.history().size() == 4);
  for (std::size_t i = 1; i < full.history().size(); ++i) CHECK(full.history()[i] <= full.history()[i - 1]);

  tuning::TuningRun first(prob, "IAO", s, {});
  first.step(2);
  CHECK(first.iterations() == 2);
  tuning::TuningRun resumed(prob, "IAO", s, {});
  resumed.set_replay(first.log());
  resumed.step(100);
  CHECK(resumed.evaluated() == full.nfev() - first.nfev());
  CHECK(resumed.best_f() == full.best_f());
  CHECK(resumed.history() == full.history());
  for (int j = 0; j < space->dim(); ++j) CHECK(resumed.best_x()[j] == full.best_x()[j]);

  // A log from another seed is refused at the first batch.
  optim::Settings other = s;
  other.seed = 10;
  tuning::TuningRun wrong(prob, "IAO", other, {});
  wrong.set_replay(first.log());
  CHECK_THROWS_AS(wrong.step(1), std::invalid_argument);
}

TEST_CASE("NavigationProblem rejects bad input with named errors") {
  auto space = space1();
  CHECK_THROWS_AS(tuning::NavigationProblem(space, {}, {}), std::invalid_argument);
  sim::Map bad = two_boxes();
  bad.start = {150, 150};  // inside the box
  try {
    tuning::NavigationProblem p(space, {two_boxes(), bad}, {});
    FAIL("expected an exception");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("maps[1]") != std::string::npos);
  }
  tuning::NavigationOptions o;
  o.seeds.clear();
  CHECK_THROWS_AS(tuning::NavigationProblem(space, {two_boxes()}, o), std::invalid_argument);
  // Found by tests/python/test_fuzz_boundaries.py (same bounds as run_batch): options needing
  // millions of collision sub-steps a step, and thread counts libgomp cannot create.
  tuning::NavigationOptions tiny;
  tiny.episode.robot.radius = 1e-300;
  CHECK_THROWS_WITH_AS(tuning::NavigationProblem(space, {two_boxes()}, tiny),
                       doctest::Contains("maps[0] ('two-boxes'): radius, substep_fraction"), std::invalid_argument);
  tuning::NavigationOptions many;
  many.threads = 100000;
  CHECK_THROWS_WITH_AS(tuning::NavigationProblem(space, {two_boxes()}, many),
                       "threads: must be at most 1024, got 100000", std::invalid_argument);
}

TEST_CASE("TuningRun seeded with the start controller never ends worse and replays exactly") {
  auto space = space1();
  tuning::NavigationOptions o;
  auto prob = std::make_shared<tuning::NavigationProblem>(space, std::vector<sim::Map>{two_boxes()}, o);
  const optim::Vector start = space->encode(space->base());
  optim::Vector f_start(1);
  prob->evaluate_batch(optim::RowMatrix(start.transpose()), f_start);
  optim::Settings s;
  s.pop_size = 6;
  s.max_iter = 3;
  s.seed = 9;
  s.x0 = start.transpose();
  tuning::TuningRun full(prob, "IAO", s, {});
  full.step(100);
  CHECK(full.best_f() <= f_start[0]);
  CHECK(full.log().values[0] == f_start[0]);  // the start is the first candidate evaluated

  tuning::TuningRun first(prob, "IAO", s, {});
  first.step(1);
  tuning::TuningRun resumed(prob, "IAO", s, {});
  resumed.set_replay(first.log());
  resumed.step(100);
  CHECK(resumed.history() == full.history());
  CHECK(resumed.evaluated() == full.nfev() - first.nfev());

  // An unseeded run asks for a different first batch: the seeded log is refused.
  optim::Settings plain = s;
  plain.x0 = optim::RowMatrix();
  tuning::TuningRun wrong(prob, "IAO", plain, {});
  wrong.set_replay(first.log());
  CHECK_THROWS_AS(wrong.step(1), std::invalid_argument);
}

TEST_CASE("type-1 tuning drives the type-1 form of each decoded candidate (1 and 2 threads)") {
  // Used to throw "a type-1 system needs scale 1 and lag 0" from the first candidate.
  auto space = space1();
  std::vector<sim::Map> maps{two_boxes()};
  const optim::RowMatrix X = population(*space, 4, 3);
  optim::Vector f1(4), f2(4);
  for (int threads : {1, 2}) {
    tuning::NavigationOptions o;
    o.type1 = true;
    o.threads = threads;
    o.episode.clearance = false;
    tuning::NavigationProblem p(space, maps, o);
    p.evaluate_batch(X, threads == 1 ? f1 : f2);
  }
  for (int i = 0; i < 4; ++i) {
    CHECK(f1[i] == f2[i]);
    // reference: decode, make type-1, drive
    sim::FuzzyController c = sim::FuzzyController::type1(space->decode(X.row(i).data()));
    sim::World w(maps[0]);
    sim::EpisodeOptions eo;
    eo.clearance = false;
    CHECK(f1[i] == sim::run_episode(w, c, eo).cost);
  }
}

TEST_CASE("run_episode calls its interrupt check every 1024 steps and stops when it throws") {
  sim::Map m = two_boxes();
  sim::World w(m);
  sim::FuzzyController c(fuzzy::paper_controller(1));
  sim::EpisodeOptions eo;
  eo.robot.v_max = 1e-3;  // gets nowhere: would time out after max_steps
  eo.max_steps = 100000;
  eo.clearance = false;
  int calls = 0;
  auto check = [&] {
    if (++calls == 3) throw std::runtime_error("stop");
  };
  CHECK_THROWS_WITH_AS(sim::run_episode(w, c, eo, nullptr, check), "stop", std::runtime_error);
  CHECK(calls == 3);
  // a start within goal_tolerance of the goal is refused
  m.start = {m.goal.x - 2.0, m.goal.y};
  sim::World w2(m);
  CHECK_THROWS_WITH_AS(sim::run_episode(w2, c, sim::EpisodeOptions{}), doctest::Contains("goal_tolerance"),
                       std::invalid_argument);
}
