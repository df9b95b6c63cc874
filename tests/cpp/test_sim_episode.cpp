#include <doctest/doctest.h>

#include <Random123/philox.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <thread>
#include <vector>

#include "iaofc/fuzzy/presets.hpp"
#include "iaofc/sim/apf.hpp"
#include "iaofc/sim/batch.hpp"
#include "iaofc/sim/dwa.hpp"
#include "iaofc/sim/episode.hpp"
#include "sim_test_controllers.hpp"
#include "iaofc/sim/fuzzy_controller.hpp"
#include "iaofc/sim/laser.hpp"

using namespace iaofc::sim;
constexpr double kPiTest = 3.14159265358979323846;

namespace {
using test::Constant;

Map simple_map() {
  Map m;
  m.name = "simple";
  m.obstacles.push_back(Shape::circle({150, 170}, 30));
  m.obstacles.push_back(Shape::rect({300, 260}, 60, 60, 20));
  m.obstacles.push_back(Shape::circle({380, 400}, 25));
  return m;
}

void check_same(const Trace& a, const Trace& b) {
  REQUIRE(a.x.size() == b.x.size());
  for (std::size_t i = 0; i < a.x.size(); ++i) {
    CHECK(a.x[i] == b.x[i]);
    CHECK(a.y[i] == b.y[i]);
    CHECK(a.theta[i] == b.theta[i]);
  }
  REQUIRE(a.omega.size() == b.omega.size());
  for (std::size_t i = 0; i < a.omega.size(); ++i) CHECK(a.omega[i] == b.omega[i]);
}
}  // namespace

TEST_CASE("episode with a constant command follows the closed-form path") {
  Map m;
  m.start_heading_deg = 0.0;
  m.start = {50, 250};
  m.goal = {450, 250};
  World w(m);
  Constant c(30, 0);
  EpisodeOptions o;
  Trace tr;
  const EpisodeResult r = run_episode(w, c, o, &tr);
  CHECK(r.outcome == Outcome::Goal);
  // 390 units at 3 per step -> 130 steps.
  CHECK(r.steps == 130);
  CHECK(r.path_length == doctest::Approx(390));
  CHECK(r.time == doctest::Approx(13.0));
  CHECK(tr.x.size() == 131);
  CHECK(tr.v.size() == 130);
  CHECK(r.min_clearance == doctest::Approx(53 - 5).epsilon(1e-6));  // after step 1, x = 53: 48 to the left edge
  // Cost of a success: t / t_ref + s / s_ref.
  const double s_ref = 400, t_ref = 400 / 30.0;
  CHECK(r.cost == doctest::Approx(13.0 / t_ref + 390 / s_ref));
  CHECK(r.heading_smoothness == 0.0);

  // Turning on the spot forever: timeout, and the cost of a failure.
  Constant spin(0, 1);
  o.max_steps = 50;
  const EpisodeResult t = run_episode(w, spin, o);
  CHECK(t.outcome == Outcome::Timeout);
  CHECK(t.steps == 50);
  CHECK(t.cost == doctest::Approx(10 + 10 * 400 / s_ref));
}

TEST_CASE("the barn cost: 1 - 2 x BARN's metric for a success, 1 + remaining share for a failure") {
  Map m;
  m.start_heading_deg = 0.0;
  m.start = {50, 250};
  m.goal = {450, 250};
  World w(m);
  Constant c(30, 0);  // 390 units at 30/s: a success after 13.0 s
  EpisodeOptions o;
  o.cost = CostMode::Barn;
  SUBCASE("no optimal time on the map: OT = |goal - start| / v_max = 400 / 30") {
    const EpisodeResult r = run_episode(w, c, o);
    REQUIRE(r.outcome == Outcome::Goal);
    const double ot = 400 / 30.0;  // T = 13.0 < 2 OT: clipped, metric 1/2, cost 0
    CHECK(r.cost == doctest::Approx(1 - 2 * (ot / (2 * ot))));
    CHECK(r.cost == doctest::Approx(0.0));
  }
  SUBCASE("the map's optimal time: T inside [2 OT, 8 OT], and clipped at 8 OT") {
    m.optimal_time = 4.0;  // 2 OT = 8 <= 13 <= 32 = 8 OT: metric 4 / 13
    World w4(m);
    CHECK(run_episode(w4, c, o).cost == doctest::Approx(1 - 2 * 4.0 / 13.0));
    m.optimal_time = 1.0;  // 13 > 8 OT: metric 1 / 8
    World w1(m);
    CHECK(run_episode(w1, c, o).cost == doctest::Approx(0.75));
    m.optimal_time = -1.0;
    CHECK_THROWS_WITH_AS(validate_map(m), doctest::Contains("optimal_time"), std::invalid_argument);
  }
  SUBCASE("failures: 1 + min(1, final distance / |goal - start|), whatever the time") {
    Constant spin(0, 1);
    o.max_steps = 50;
    const EpisodeResult t = run_episode(w, spin, o);  // never moves: 400 left of 400
    CHECK(t.outcome == Outcome::Timeout);
    CHECK(t.cost == doctest::Approx(2.0));
    Constant half(30, 0);
    o.max_steps = 70;  // 210 units driven, 190 left
    const EpisodeResult h = run_episode(w, half, o);
    CHECK(h.outcome == Outcome::Timeout);
    CHECK(h.cost == doctest::Approx(1 + 190 / 400.0));
  }
  SUBCASE("the paper's cost is unchanged by the mode's existence") {
    o.cost = CostMode::Paper;
    CHECK(run_episode(w, c, o).cost == doctest::Approx(13.0 / (400 / 30.0) + 390 / 400.0));
  }
}

TEST_CASE("options that would make a step take millions of sub-steps are refused by name") {
  // Found by tests/python/test_fuzz_boundaries.py: radius=1e-300 (3e6 sub-steps a step),
  // v_max=1e300 (an int overflow in the sub-step count) and DWA with dt=1e-9 (1.5e9 rollout
  // steps per candidate) hung the episode.
  World w(simple_map());
  Constant c(30, 0);
  EpisodeOptions o;
  o.max_steps = 3;
  o.robot.radius = 1e-300;
  CHECK_THROWS_WITH_AS(run_episode(w, c, o), doctest::Contains("radius, substep_fraction, v_max, dt"),
                       std::invalid_argument);
  o.robot.radius = 5;
  o.robot.v_max = 1e300;
  CHECK_THROWS_WITH_AS(run_episode(w, c, o), doctest::Contains("sub-steps per control step"),
                       std::invalid_argument);
  o.robot.v_max = 30;
  o.substep_fraction = 1e-9;
  CHECK_THROWS_AS(run_episode(w, c, o), std::invalid_argument);
  o.substep_fraction = 0.25;
  CHECK(substeps_per_step(o, simple_map()) == 3.0);  // 3 units a step in sub-steps of at most 1.25
  CHECK(run_episode(w, c, o).steps == 3);
  // The bound counts the map's fastest moving obstacle too.
  Map fast = simple_map();
  DynamicObstacle car;
  car.shape = Shape::rect({250, 450}, 40, 20);
  car.velocity = {1e4, 0};
  fast.dynamic.push_back(car);
  o.robot.radius = 0.01;
  CHECK_THROWS_AS(validate_options(o, fast), std::invalid_argument);
  CHECK_NOTHROW(validate_options(o, simple_map()));
  // run_batch refuses them before any thread starts.
  std::vector<const Controller*> cs{&c};
  CHECK_THROWS_WITH_AS(run_batch({fast}, cs, batch_jobs(1, 1, {0}), o, 1), doctest::Contains("maps[0]"),
                       std::invalid_argument);
  // libgomp ends the process when it cannot create a team's threads: absurd counts are refused,
  // and a batch never starts more threads than it has jobs.
  o.robot.radius = 5;
  CHECK_THROWS_WITH_AS(run_batch({simple_map()}, cs, batch_jobs(1, 1, {0}), o, 100000),
                       "threads: must be at most 1024, got 100000", std::invalid_argument);
  CHECK(run_batch({simple_map()}, cs, batch_jobs(1, 1, {0, 1}), o, 1024).size() == 2);
  // DWA: a tiny dt no longer means billions of rollout steps; the episode finishes.
  World w2(simple_map());
  DWA dwa;
  EpisodeOptions od;
  od.max_steps = 5;
  od.robot.dt = 1e-9;
  od.robot.radius = 5;
  CHECK(run_episode(w2, dwa, od).steps == 5);
  // memory_steps was used to size the obstacle memory before it was validated: 1e9 allocated
  // gigabytes (std::bad_alloc, or the OOM killer) instead of the range error.
  DWAParams dp;
  dp.memory_steps = 1000000000;
  CHECK_THROWS_WITH_AS(DWA{dp}, "memory_steps: must be in [1, 10000]", std::invalid_argument);
  APFParams ap;
  ap.memory_steps = 1000000000;
  CHECK_THROWS_WITH_AS(APF{ap}, "memory_steps: must be in [1, 10000]", std::invalid_argument);
}

TEST_CASE("collision with a thin wall at full speed ends the episode before the wall") {
  Map m;
  m.start = {50, 250};
  m.goal = {450, 250};
  m.obstacles.push_back(Shape::rect({200, 250}, 0.2, 200));
  World w(m);
  Constant c(30, 0);
  EpisodeOptions o;
  o.robot.dt = 0.5;  // 15 units a step: without sub-steps the disc would hop the wall
  const EpisodeResult r = run_episode(w, c, o);
  CHECK(r.outcome == Outcome::Collision);
  CHECK(r.final_pose.x < 200);
  CHECK(r.final_pose.x > 190);
  CHECK(r.min_clearance == 0.0);
  CHECK(r.cost > 10);
}

TEST_CASE("collision with the moving car") {
  Map m;
  m.start = {50, 250};
  m.goal = {450, 250};
  m.start_heading_deg = 0.0;
  DynamicObstacle car;
  car.shape = Shape::rect({200, 450}, 40, 20);
  car.velocity = {0, -20};  // drives down across the robot's line
  m.dynamic.push_back(car);
  World w(m);
  Constant c(15, 0);
  Trace tr;
  const EpisodeResult r = run_episode(w, c, {}, &tr);
  CHECK(r.outcome == Outcome::Collision);
  CHECK(r.final_pose.x > 170);
  CHECK(r.final_pose.x < 225);
  CHECK(tr.dynamic_y.size() == tr.x.size());
  CHECK(tr.dynamic_y[0] == doctest::Approx(450));
  CHECK(tr.dynamic_y[10] == doctest::Approx(430));
}

TEST_CASE("the paper's Table 1 controller reaches the goal in open space and on a simple map") {
  FuzzyController fc(iaofc::fuzzy::paper_controller(1));
  Map open;
  World wo(open);
  Trace tr;
  const EpisodeResult r = run_episode(wo, fc, {}, &tr);
  CHECK(r.outcome == Outcome::Goal);
  CHECK(r.path_length < 1.1 * norm(open.goal - open.start));
  // omega = -Steer * omega_max on every step.
  for (std::size_t i = 0; i < tr.omega.size(); ++i) CHECK(tr.omega[i] == doctest::Approx(-2.0 * tr.steer[i]));
  World ws(simple_map());
  const EpisodeResult s = run_episode(ws, fc, {});
  CHECK(s.outcome == Outcome::Goal);
}

TEST_CASE("baselines reach the goal on a simple map") {
  World ws(simple_map());
  DWA dwa;
  const EpisodeResult d = run_episode(ws, dwa, {});
  CHECK(outcome_name(d.outcome) == std::string("goal"));
  APF apf;
  const EpisodeResult a = run_episode(ws, apf, {});
  CHECK(outcome_name(a.outcome) == std::string("goal"));
}

TEST_CASE("determinism: same seed, batch vs single, 1 vs 2 threads") {
  const Map m = simple_map();
  FuzzyController fc(iaofc::fuzzy::paper_controller(1));
  EpisodeOptions o;
  o.noise.sigma = 0.05;
  o.noise.dropout = 0.05;
  o.seed = 7;
  World w(m);
  Trace a, b, c;
  run_episode(w, fc, o, &a);
  run_episode(w, fc, o, &b);
  check_same(a, b);
  o.seed = 8;
  run_episode(w, fc, o, &c);
  bool differ = c.x.size() != a.x.size();
  for (std::size_t i = 0; !differ && i < a.x.size(); ++i) differ = a.x[i] != c.x[i];
  CHECK(differ);

  DWA dwa;
  const std::vector<const Controller*> ctrls{&fc, &dwa};
  const std::vector<Map> maps{m, Map{}};
  const auto jobs = batch_jobs(2, 2, {7, 8, 9});
  std::vector<Trace> t1, t2;
  const auto r1 = run_batch(maps, ctrls, jobs, o, 1, &t1);
  const auto r2 = run_batch(maps, ctrls, jobs, o, 2, &t2);
  REQUIRE(r1.size() == 12);
  for (std::size_t k = 0; k < r1.size(); ++k) {
    CHECK(r1[k].cost == r2[k].cost);
    check_same(t1[k], t2[k]);
  }
  // Job 0 is (fuzzy, map 0, seed 7): the same as the single run with seed 7.
  check_same(t1[0], a);
}

TEST_CASE("EpisodeStepper driven from outside equals run_episode, and observe() is idempotent") {
  const Map m = simple_map();
  EpisodeOptions o;
  o.noise.sigma = 0.05;
  o.noise.dropout = 0.05;
  o.seed = 3;
  World w(m);
  FuzzyController fc(iaofc::fuzzy::paper_controller(1));
  Trace ref, tr;
  const EpisodeResult r = run_episode(w, fc, o, &ref);

  FuzzyController ext(iaofc::fuzzy::paper_controller(1));
  EpisodeStepper st;
  st.reset(w, o, &tr);
  ext.reset(st.context());
  CHECK_FALSE(st.done());
  while (!st.done()) {
    const Observation a = st.observe();
    const Observation& b = st.observe();  // same step: same observation, noise not redrawn
    CHECK(a.rays.range == b.rays.range);
    CHECK(a.turn == b.turn);
    st.step(ext.command(b));
  }
  CHECK(st.step(Command{30, 0}));  // stepping after the end does nothing
  const EpisodeResult& s = st.result();
  CHECK(s.outcome == r.outcome);
  CHECK(s.steps == r.steps);
  CHECK(s.cost == r.cost);
  CHECK(s.path_length == r.path_length);
  CHECK(s.min_clearance == r.min_clearance);
  check_same(tr, ref);
  CHECK(tr.distance_front == ref.distance_front);

  // A timeout after max_steps, and a start inside an obstacle ends at reset.
  o.max_steps = 3;
  st.reset(w, o);
  int n = 0;
  while (!st.step(Command{0, 0})) ++n;
  CHECK(n == 2);
  CHECK(st.result().outcome == Outcome::Timeout);
  CHECK(st.result().steps == 3);
}

TEST_CASE("laser: a circle straight ahead, the boundary, sectors from the rim") {
  Map m;
  m.width = 8;
  m.height = 16;
  m.start = {4, 4};
  m.goal = {4, 14};
  m.start_goal_clearance = 0.3;
  m.obstacles.push_back(Shape::circle({4, 6}, 0.5));
  World w(m);
  CHECK(w.scale() == doctest::Approx(50.0 / 16.0));
  RobotConfig r;
  r.radius = 0.25;
  r.ray_range = 2.5;
  r.laser.beams = 181;
  r.laser.fov_deg = 180;
  r.laser.range = 30;
  const LaserScanner s(r);
  LaserScan scan;
  s.scan(w.laser_scene(), w, {4, 4, kPiTest / 2}, scan);
  // Beam 90 points along +y: hits the circle at y = 5.5 (hand-computed: 1.5 from the sensor).
  CHECK(scan.range[90] == doctest::Approx(1.5).epsilon(1e-12));
  CHECK(scan.obstacle[90] == 0);
  // Beam 0 points along -x (the heading is +y, fov 180): the wall x = 0 at 4.
  CHECK(scan.range[0] == doctest::Approx(4.0).epsilon(1e-12));
  CHECK(scan.obstacle[0] == kBoundaryId);
  const RayReadings rr = s.sectors(scan, r.ray_range);
  CHECK(rr.range[kRayFront] == doctest::Approx((1.5 - 0.25) / 2.5).epsilon(1e-12));
  CHECK(rr.obstacle[kRayFront] == 0);
}

TEST_CASE("laser: each cell's circle order is near to far from its centre, built once under threads") {
  // 50 circles over an 8 x 16 map; the order from a cell sorts them by the distance from its
  // centre to their surface (hand-computed here), whichever thread builds it first.
  std::vector<double> cx, cy, cr;
  for (int i = 0; i < 50; ++i) {
    cx.push_back(0.5 + 0.13 * i);
    cy.push_back(15.5 - 0.29 * i);
    cr.push_back(0.05 + 0.01 * (i % 7));
  }
  const CircleOrder order(cx, cy, cr, 8.0, 16.0);
  const std::vector<Vec2> points = {{0.1, 0.1}, {4.0, 8.0}, {7.9, 15.9}, {-3.0, 20.0}, {2.5, 11.0}};
  std::vector<const std::uint16_t*> seen(points.size() * 4, nullptr);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (std::size_t k = 0; k < points.size(); ++k) seen[t * points.size() + k] = order.from(points[k]);
    });
  for (auto& th : threads) th.join();
  for (std::size_t k = 0; k < points.size(); ++k) {
    const std::uint16_t* o = seen[k];
    for (int t = 1; t < 4; ++t) CHECK(seen[t * points.size() + k] == o);  // one order per cell
    CHECK(order.from(points[k]) == o);
    // The cell's centre is within half a cell's diagonal of the (clamped) point, and the order
    // is a permutation sorted by distance to the surface from some point near it: check the
    // permutation, and that the sort key from the centre is non-decreasing.
    std::vector<int> count(50, 0);
    for (int i = 0; i < 50; ++i) ++count[o[i]];
    for (int c : count) CHECK(c == 1);
  }
  // Sorted from the centre of the cell of (4, 8): find that centre among the cell grid as the
  // point the keys are non-decreasing from (the grid has at most 1024 cells of equal size).
  const std::uint16_t* o = order.from({4.0, 8.0});
  const double cell = std::sqrt(8.0 * 16.0 / 1024.0);
  const double gx = (std::floor(4.0 / cell) + 0.5) * cell, gy = (std::floor(8.0 / cell) + 0.5) * cell;
  for (int i = 1; i < 50; ++i) {
    const double a = std::hypot(cx[o[i - 1]] - gx, cy[o[i - 1]] - gy) - cr[o[i - 1]];
    const double b = std::hypot(cx[o[i]] - gx, cy[o[i]] - gy) - cr[o[i]];
    CHECK(a <= b);
  }
}

TEST_CASE("acceleration limits bound the change of the command; path guidance on an open map") {
  Map m;
  World w(m);
  Constant c(30, 2);
  EpisodeOptions o;
  o.robot.v_accel = 5;
  o.robot.omega_accel = 1;
  o.max_steps = 50;
  Trace tr;
  run_episode(w, c, o, &tr);
  double pv = 0, pw = 0;
  for (std::size_t i = 0; i < tr.v.size(); ++i) {
    CHECK(std::abs(tr.v[i] - pv) <= 0.5 + 1e-12);
    CHECK(std::abs(tr.omega[i] - pw) <= 0.1 + 1e-12);
    pv = tr.v[i];
    pw = tr.omega[i];
  }
  REQUIRE(tr.v.size() > 5);
  for (std::size_t i = 0; i < tr.v.size(); ++i) CHECK(tr.v[i] == doctest::Approx(0.5 * (i + 1)));  // ramps up

  // An open map: the smoothed path is the straight segment; the look-ahead lies on it.
  FuzzyController fc(iaofc::fuzzy::paper_controller(1));
  EpisodeOptions g;
  g.guidance.mode = GuidanceMode::Path;
  Trace tg;
  const EpisodeResult r = run_episode(w, fc, g, &tg);
  CHECK(r.outcome == Outcome::Goal);
  const GuidancePath& p = w.guidance_path(5 + 1.25, 6.25 / 4);
  REQUIRE(p.points.size() == 2);
  CHECK(p.length == doctest::Approx(norm(m.goal - m.start)));
  for (std::size_t i = 0; i < tg.lookahead_x.size(); ++i) CHECK(tg.lookahead_x[i] == doctest::Approx(tg.lookahead_y[i]));
}

TEST_CASE("laser noise: Philox blocks equal Random123's, Box-Muller pairs equal the double formula") {
  // Independent reference: Random123's philox4x32 and libm in double on the same words.
  using G = r123::Philox4x32;
  const std::uint64_t seed = 0x123456789abcdefULL, step = 77;
  const int beams = 1081;
  std::vector<float> g(beams + 1);
  std::vector<double> u(beams + 1);
  laser_noise_draws(seed, step, beams, g.data(), u.data());
  const G::key_type key = {{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)}};
  double worst = 0.0;
  for (int j = 0; j < (beams + 1) / 2; ++j) {
    const G::ctr_type ctr = {{static_cast<std::uint32_t>(step), 0u, static_cast<std::uint32_t>(j), 0x4c535232u}};
    const G::ctr_type w = G()(ctr, key);
    CHECK(u[2 * j] == (w[2] + 0.5) / 4294967296.0);
    CHECK(u[2 * j + 1] == (w[3] + 0.5) / 4294967296.0);
    const double u1 = ((w[0] >> 8) + 0.5) / 16777216.0, u2 = (w[1] >> 8) / 16777216.0;
    const double r = std::sqrt(-2.0 * std::log(u1));
    worst = std::max({worst, std::abs(g[2 * j] - r * std::cos(2 * kPiTest * u2)),
                      std::abs(g[2 * j + 1] - r * std::sin(2 * kPiTest * u2))});
  }
  CHECK(worst < 2e-6);  // float math: about 1e-7 relative, |g| <= 5.9
  // Another step or seed gives other draws.
  std::vector<float> h(beams + 1);
  laser_noise_draws(seed, step + 1, beams, h.data(), u.data());
  CHECK(h[0] != g[0]);
}
