// The move_base baseline against hand computations: a rollout's cost on a tiny costmap worked out
// on paper (distances in cells, the footprint's outline cells), its rejections (a lethal cell under
// the outline; a wall of inscribed cells between the robot and its local goal), and move_base's
// recovery sequence in a hand-built dead end (a closed ring of hits around the robot).
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "iaofc/core/pi.hpp"
#include "iaofc/sim/costmap.hpp"
#include "iaofc/sim/map.hpp"
#include "iaofc/sim/move_base.hpp"
#include "iaofc/sim/trajectory_planner.hpp"

using namespace iaofc::sim;

namespace {
// A 40 x 20 grid of 0.05 m cells (2 x 1 m), a plan along row 10 (y = 0.525) from x = 0.1 to 1.9.
struct Tiny {
  std::vector<std::uint8_t> cost = std::vector<std::uint8_t>(40 * 20, 0);
  std::vector<Vec2> plan;
  TrajectoryPlannerParams p;
  Tiny() {
    for (int k = 0; k <= 36; ++k) plan.push_back({0.1 + 0.05 * k, 0.525});
    p.half_length = 0.06;  // a small footprint, so that it fits the tiny grid
    p.half_width = 0.04;
  }
  CostWindow window() const {
    CostWindow w;
    w.cost = cost.data();
    w.stride = 40;
    w.nx = 40;
    w.ny = 20;
    w.res = 0.05;
    return w;
  }
  void column(int i, std::uint8_t c) {
    for (int j = 0; j < 20; ++j) cost[static_cast<std::size_t>(j) * 40 + i] = c;
  }
};
}  // namespace

TEST_CASE("move_base: a rollout's cost worked out by hand") {
  Tiny t;
  t.column(14, 100);  // the footprint's front edge reaches column 14 only at the rollout's end
  TrajectoryPlanner tp;
  tp.reset(t.p, 40, 20, t.plan.size());
  tp.set_plan(t.plan.data(), t.plan.size());
  const Pose q{0.5, 0.625, 0.0};  // cell (10, 12)
  const CostWindow w = t.window();
  tp.compute_maps(w, q);
  // Path map: rows from row 10; goal map: 4-connected cells from the last plan point's cell (38, 10).
  CHECK(tp.path_dist_at(13, 12) == 2);
  CHECK(tp.goal_dist_at(13, 12) == (38 - 13) + (12 - 10));
  // v = 0.1 m/s from v = 0.1: 0.1 * 2 / 0.02 = 10 points, dt 0.2, x = 0.5 + 0.02 k (k < 10): the
  // last at x = 0.68, cell (13, 12); its front edge at x = 0.74 lies in column 14 (cost 100).
  const Trajectory r = tp.score(w, q, 0.1, 0.0, 0.1, 0.0);
  CHECK(r.points == 10);
  CHECK(r.end.x == doctest::Approx(0.68));
  CHECK(r.cost == doctest::Approx(0.75 * 0.05 * 2 + 1.0 * 0.05 * 27 + 0.1 * 100));
  // Standing still scores its own cell: one point, the outline at x 0.44 .. 0.56 (no band).
  const Trajectory s = tp.score(w, q, 0.0, 0.0, 0.0, 0.0);
  CHECK(s.points == 1);
  CHECK(s.cost == doctest::Approx(0.75 * 0.05 * 2 + 1.0 * 0.05 * ((38 - 10) + 2)));
  // The outline of the footprint at the start: columns 8..11 (x 0.44 .. 0.56) of rows 11..13.
  t.cost[static_cast<std::size_t>(13) * 40 + 11] = 60;  // a corner cell
  t.cost[static_cast<std::size_t>(12) * 40 + 10] = 250;  // the centre: inside, not on the outline
  CHECK(tp.footprint_cost(w, q.x, q.y, q.theta) == 60.0);
  t.cost[static_cast<std::size_t>(13) * 40 + 11] = kCostLethal;
  CHECK(tp.footprint_cost(w, q.x, q.y, q.theta) == -1.0);
  CHECK(tp.footprint_cost(w, 0.02, 0.5, 0.0) == -3.0);  // the rear corners off the grid
}

TEST_CASE("move_base: lethal cells reject a rollout, an inscribed wall cuts the goal off") {
  Tiny t;
  // Lethal cells where the front edge ends up (column 14, rows 11..13); the maps go around them.
  for (int j = 11; j <= 13; ++j) t.cost[static_cast<std::size_t>(j) * 40 + 14] = kCostLethal;
  TrajectoryPlanner tp;
  tp.reset(t.p, 40, 20, t.plan.size());
  tp.set_plan(t.plan.data(), t.plan.size());
  const Pose q{0.5, 0.625, 0.0};
  tp.compute_maps(t.window(), q);
  CHECK(tp.goal_dist_at(13, 12) == (38 - 13) + (12 - 10));
  CHECK(tp.score(t.window(), q, 0.1, 0.0, 0.1, 0.0).cost == -1.0);
  // A whole lethal column also cuts the maps: the first point already has no way to the goal (-2).
  t.column(14, kCostLethal);
  tp.compute_maps(t.window(), q);
  CHECK(tp.score(t.window(), q, 0.1, 0.0, 0.1, 0.0).cost == -2.0);
  // An inscribed column is passable for the outline (only lethal cells reject it) but no path to
  // the local goal crosses it: every cell on this side is unreachable, so the rollout is -2.
  t.column(14, kCostInscribed);
  tp.compute_maps(t.window(), q);
  CHECK(tp.goal_dist_at(13, 12) == 40 * 20 + 1);
  CHECK(tp.score(t.window(), q, 0.1, 0.0, 0.1, 0.0).cost == -2.0);
}

TEST_CASE("move_base: the best of the samples, and the escape when nothing is legal") {
  Tiny t;
  TrajectoryPlanner tp;
  tp.reset(t.p, 40, 20, t.plan.size());
  tp.set_plan(t.plan.data(), t.plan.size());
  const Pose q{0.5, 0.525, 0.0};  // on the plan, facing along it
  tp.compute_maps(t.window(), q);
  // The fastest straight rollout gets nearest the goal on the path: it wins.
  const Trajectory b = tp.find_best(t.window(), q, 0.5, 0.0);
  CHECK(b.vx == doctest::Approx(0.5));
  CHECK(b.vth == 0.0);
  // Boxed in by lethal cells on the outline of the start pose: every rollout (its first point is
  // the start) is illegal; the planner backs up at escape_vel and enters escape mode.
  t.cost[static_cast<std::size_t>(10) * 40 + 11] = kCostLethal;  // on the front edge (x = 0.56)
  tp.compute_maps(t.window(), q);
  const Trajectory e = tp.find_best(t.window(), q, 0.0, 0.0);
  CHECK(e.vx == -0.5);
  CHECK(e.cost == 1.0);
  CHECK(tp.escaping());
}

TEST_CASE("move_base: a closed dead end runs the recoveries in move_base's order, then aborts") {
  for (const bool clears : {false, true}) {
    CAPTURE(clears);
    Map map;
    map.width = 6.0;
    map.height = 6.0;
    map.start = {3.0, 3.0};
    map.goal = {3.0, 5.5};
    EpisodeContext ctx;
    ctx.map = &map;
    ctx.robot.dt = 0.05;
    ctx.start = map.start;
    ctx.goal = map.goal;
    ctx.scan_beams = 720;
    // A ring of hits 1.2 m around the robot: inside the conservative reset's 3 m square, outside
    // the aggressive reset's 1.84 m one.
    LaserScan scan;
    scan.origin = map.start;
    for (int k = 0; k < 720; ++k) {
      const double a = 2.0 * iaofc::core::kPi * k / 720;
      scan.points.push_back({3.0 + 1.2 * std::cos(a), 3.0 + 1.2 * std::sin(a)});
    }
    MoveBaseParams p;
    p.reset_clears = clears;
    MoveBase mb(p);
    mb.reset(ctx);
    Pose q{3.0, 3.0, 0.0};
    std::vector<MoveBase::State> seen;
    int rotating_steps = 0, recoveries = 0;
    bool moved_on = false;
    for (int step = 0; step < 2000; ++step) {
      Observation obs;
      obs.step = step;
      obs.pose = q;
      obs.scan = step == 0 ? &scan : nullptr;  // marked once (a reset may then forget it)
      const Command c = mb.command(obs);
      if (mb.recoveries_run() != recoveries) {
        recoveries = mb.recoveries_run();
        seen.push_back(mb.state());
      }
      if (c.omega != 0.0 && c.v == 0.0 && mb.state() == MoveBase::State::Clearing) {
        ++rotating_steps;
        CHECK(c.omega >= 0.314);
        CHECK(c.omega <= 1.57);
      }
      q.theta += c.omega * 0.05;
      q.x += c.v * std::cos(q.theta) * 0.05;
      q.y += c.v * std::sin(q.theta) * 0.05;
      if (mb.state() == MoveBase::State::Controlling) moved_on = true;
      if (mb.state() == MoveBase::State::Aborted || moved_on) break;
    }
    if (!clears) {
      // planner_patience (5 s) before each of the four behaviours, two full turns, then abort.
      CHECK(mb.state() == MoveBase::State::Aborted);
      CHECK(mb.recoveries_run() == 4);
      CHECK(rotating_steps > 2 * static_cast<int>(2 * iaofc::core::kPi / (1.57 * 0.05)) - 4);
    } else {
      // The aggressive reset (the third behaviour) forgets the ring: a plan, and control.
      CHECK(moved_on);
      CHECK(mb.recoveries_run() == 3);
    }
  }
}
