// The sensed costmap and its guidance: marking and inflation against hand-computed cells,
// the replanning trigger, and no allocation per update. (numpy references:
// tests/python/test_sim_costmap.py.)
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "iaofc/sim/costmap.hpp"
#include "iaofc/sim/grid_planner.hpp"
#include "iaofc/sim/guidance.hpp"

using namespace iaofc::sim;

namespace {
GuidanceOptions sensed_options(double replan_hz) {
  GuidanceOptions g;
  g.mode = GuidanceMode::Costmap;
  g.lookahead = 1.0;
  g.resolution = 0.05;
  g.obstacle_range = 2.5;
  g.raytrace_range = 3.0;
  g.inscribed_radius = 0.267;
  g.inflation_radius = 0.30;
  g.cost_scaling_factor = 10.0;
  g.replan_hz = replan_hz;
  return g;
}

// Hit points on the horizontal segment y = y0, x in [x0, x1].
std::vector<Vec2> wall(double y0, double x0, double x1, int n) {
  std::vector<Vec2> h;
  for (int k = 0; k < n; ++k) h.push_back({x0 + (x1 - x0) * k / (n - 1), y0});
  return h;
}
}  // namespace

TEST_CASE("costmap: a hit marks its cell; costs fall with the distance as costmap_2d's inflation") {
  Costmap cm;
  cm.reset(4.0, 4.0, CostmapOptions{});
  CHECK(cm.nx() == 80);
  CHECK(cm.ny() == 80);
  const Vec2 hit{2.02, 2.02};
  cm.update({1.02, 1.02}, &hit, 1);
  CHECK(cm.num_marked() == 1);
  const std::uint8_t* c = cm.costs();
  auto at = [&](int i, int j) { return static_cast<int>(c[j * 80 + i]); };
  CHECK(at(40, 40) == kCostLethal);
  CHECK(at(45, 40) == kCostInscribed);                                   // 0.25 m
  CHECK(at(46, 40) == static_cast<int>(252 * std::exp(-10 * (0.30 - 0.267))));  // 0.30 m: 181
  CHECK(at(46, 40) == 181);
  CHECK(at(47, 40) == 0);  // beyond 0.30 m
  // A beam from the same sensor through the mark to a farther hit clears it.
  const Vec2 far{2.52, 2.52};
  cm.update({1.02, 1.02}, &far, 1);
  CHECK(cm.marked()[40 * 80 + 40] == 0);
  CHECK(cm.marked()[50 * 80 + 50] == 1);
  CHECK(at(45, 40) == 0);
  CHECK(cm.last_added() == 1);
  CHECK(cm.last_removed() == 1);
}

TEST_CASE("costmap: bad options are named") {
  Costmap cm;
  CostmapOptions o;
  o.obstacle_range = -1;
  CHECK_THROWS_WITH_AS(cm.reset(4, 4, o), doctest::Contains("obstacle_range"), std::invalid_argument);
  o = CostmapOptions{};
  o.resolution = 1e-4;
  CHECK_THROWS_WITH_AS(cm.reset(400, 400, o), doctest::Contains("path_resolution"), std::invalid_argument);
}

TEST_CASE("costmap guidance: a wall across the path triggers a replan around it; hits elsewhere do not") {
  CostmapGuidance g;
  const Vec2 goal{4.0, 14.0};
  g.reset(8.0, 16.0, goal, sensed_options(1e-3), 0.05, false);  // scheduled: the first plan only
  const Vec2 pos{4.0, 2.0}, origin{4.0, 2.1};
  Vec2 la = g.update(origin, nullptr, 0, pos, 0);
  CHECK(g.stats().plans == 1);
  CHECK(la.x == doctest::Approx(4.0).epsilon(0.02));  // straight ahead on the empty map
  CHECK(la.y == doctest::Approx(3.0).epsilon(0.02));
  const double* before = &g.path().s[0];
  const std::size_t capacity = g.path().points.capacity();

  // Behind the robot: no cell of the path becomes blocked.
  std::vector<Vec2> behind = wall(1.0, 3.0, 5.0, 50);
  g.update(origin, behind.data(), behind.size(), pos, 1);
  CHECK(g.stats().plans == 1);
  CHECK(g.stats().triggered_plans == 0);

  // A wall 2 m ahead from x = 2 to 6 (within obstacle_range): the straight path is blocked.
  std::vector<Vec2> ahead = wall(4.1, 2.0, 6.0, 200);
  la = g.update(origin, ahead.data(), ahead.size(), pos, 2);
  CHECK(g.stats().plans == 2);
  CHECK(g.stats().triggered_plans == 1);
  CHECK(g.stats().failed_plans == 0);
  // The new path keeps out of the inscribed band: it goes around an end of the marked part of
  // the wall (x in 4 -+ 1.5: the hits closer than obstacle_range 2.5 to the sensor).
  const Costmap& cm = g.costmap();
  double x_at_wall = NAN;
  for (const Vec2& p : g.path().points) {
    CHECK(cm.costs()[cm.clamped_cell_of(p)] < kCostInscribed);
    if (std::abs(p.y - 4.1) < 0.05) x_at_wall = p.x;
  }
  INFO("x at the wall: ", x_at_wall);
  CHECK((x_at_wall < 2.5 - 0.267 || x_at_wall > 5.5 + 0.267));
  CHECK((x_at_wall > 2.0 && x_at_wall < 6.0));  // through the unseen part
  // No allocation per update: the path's buffers are the same.
  CHECK(&g.path().s[0] == before);
  CHECK(g.path().points.capacity() == capacity);
  CHECK(g.remaining_fraction() > 0.9);
  CHECK(g.remaining_fraction() <= 1.0);
}

TEST_CASE("grid planner: the cheapest path prefers free cells to the inflation band") {
  // 1 x 3 cells wide corridor: straight through a cost-200 cell or around through free ones.
  const int nx = 5, ny = 3;
  std::vector<std::uint8_t> cost(nx * ny, 0);
  cost[1 * nx + 2] = 200;  // the middle of the middle row
  GridPlanner p;
  p.reset(nx, ny);
  REQUIRE(p.plan(cost.data(), 1 * nx + 0, 1 * nx + 4));
  // Straight: 50 + 210 + 50 + 50 = 360; around: 50 + 2 sqrt2 * 50 + 50 = 241.4.
  CHECK(p.cost() == doctest::Approx(100.0 + 100.0 * std::sqrt(2.0)));
  for (const int c : p.cells()) CHECK(c != 1 * nx + 2);
  cost[0 * nx + 2] = cost[2 * nx + 2] = kCostLethal;
  REQUIRE(p.plan(cost.data(), 1 * nx + 0, 1 * nx + 4));
  CHECK(p.cost() == doctest::Approx(50.0 + navfn_cell_cost(200) + 50.0 + 50.0));
}
