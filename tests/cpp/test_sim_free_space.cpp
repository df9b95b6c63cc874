// The static free-space check (free_space.hpp) on hand-built maps whose answer follows from
// their geometry, and random_map's ensure_path.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "iaofc/sim/free_space.hpp"
#include "iaofc/sim/map.hpp"
#include "iaofc/sim/random_map.hpp"

using namespace iaofc::sim;

namespace {

Map open_map() {
  Map m;
  m.name = "open";
  m.start = {10, 10};
  m.goal = {450, 450};
  return m;
}

// A wall 20 thick across the map at y = 240..260, with a gap [a, a + w] (none if w <= 0).
Map wall_map(double a, double w) {
  Map m = open_map();
  if (w <= 0) {
    m.obstacles.push_back(Shape::rect({250, 250}, 500, 20));
    return m;
  }
  m.obstacles.push_back(Shape::rect({a / 2, 250}, a, 20));
  const double b = a + w;
  m.obstacles.push_back(Shape::rect({(b + 500) / 2, 250}, 500 - b, 20));
  return m;
}

// A square frame 10 thick around the goal (250, 250), inner side 60; a gap of `gap` in its
// top side (none if gap <= 0).
Map ring_map(double gap) {
  Map m = open_map();
  m.goal = {250, 250};
  m.obstacles.push_back(Shape::rect({250, 215}, 70, 10));  // bottom
  m.obstacles.push_back(Shape::rect({215, 250}, 10, 70));  // left
  m.obstacles.push_back(Shape::rect({285, 250}, 10, 70));  // right
  if (gap <= 0) {
    m.obstacles.push_back(Shape::rect({250, 285}, 70, 10));
  } else {
    const double l = (70 - gap) / 2;  // two pieces of the top side
    m.obstacles.push_back(Shape::rect({215 + l / 2, 285}, l, 10));
    m.obstacles.push_back(Shape::rect({285 - l / 2, 285}, l, 10));
  }
  return m;
}

double clearance_at(const Map& m, Vec2 p) {
  double d = std::min(std::min(p.x, m.width - p.x), std::min(p.y, m.height - p.y));
  for (const Shape& s : m.obstacles) d = std::min(d, s.distance_to(p));
  return d;
}

// The polyline's promises: from start to goal, steps no longer than a cell diagonal, every
// vertex `clearance` clear, every point of it clearance - h / sqrt(2) clear.
void check_polyline(const Map& m, const FreeSpacePath& p, double clearance, double h) {
  REQUIRE(p.exists);
  REQUIRE(p.points.size() >= 3);
  CHECK(p.points.front() == m.start);
  CHECK(p.points.back() == m.goal);
  const double slack = h / std::sqrt(2.0);
  for (std::size_t k = 0; k < p.points.size(); ++k) {
    CHECK(clearance_at(m, p.points[k]) >= clearance);
    if (k == 0) continue;
    const Vec2 a = p.points[k - 1], b = p.points[k];
    CHECK(norm(b - a) <= h * std::sqrt(2.0) + 1e-9);
    for (int t = 1; t < 8; ++t)
      CHECK(clearance_at(m, a + (t / 8.0) * (b - a)) >= clearance - slack - 1e-9);
  }
}

bool same_shape(const Shape& a, const Shape& b) {
  if (a.kind != b.kind || a.points.size() != b.points.size()) return false;
  for (std::size_t k = 0; k < a.points.size(); ++k)
    if (!(a.points[k] == b.points[k])) return false;
  return a.center == b.center && a.radius == b.radius && a.size == b.size && a.angle_deg == b.angle_deg;
}

bool same_map(const Map& a, const Map& b) {
  if (a.obstacles.size() != b.obstacles.size() || a.dynamic.size() != b.dynamic.size()) return false;
  for (std::size_t k = 0; k < a.obstacles.size(); ++k)
    if (!same_shape(a.obstacles[k], b.obstacles[k])) return false;
  for (std::size_t k = 0; k < a.dynamic.size(); ++k)
    if (!same_shape(a.dynamic[k].shape, b.dynamic[k].shape) ||
        !(a.dynamic[k].waypoints[0] == b.dynamic[k].waypoints[0]))
      return false;
  return true;
}

template <class F>
std::string error_of(const F& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("free space: an open map has a path, and its polyline keeps its promises") {
  const Map m = open_map();
  CHECK(path_exists(m));
  for (double h : {1.0, 2.0, 3.0, 7.0}) {
    const FreeSpacePath p = free_space_path(m, 7.0, h);
    check_polyline(m, p, 7.0, h);
    // Nothing in the way: the fewest 8-connected steps go along the diagonal, one cell each.
    const double cell = 500.0 / std::ceil(500.0 / h);
    CHECK(static_cast<double>(p.points.size() - 2) <= 440.0 / cell + 3);
  }
  CHECK(kDefaultPathClearance == 7.0);
  CHECK(kDefaultPathResolution == 2.0);
}

TEST_CASE("free space: a wall across the whole map leaves no path, whatever the clearance") {
  const Map m = wall_map(0, 0);
  for (double c : {0.5, 5.0, 7.0})
    for (double h : {1.0, 2.0, 5.0}) CHECK_FALSE(path_exists(m, c, h));
  CHECK_FALSE(free_space_path(m).exists);
  CHECK(free_space_path(m).points.empty());
}

TEST_CASE("free space: a gap in the wall is passable when wider than 2 x clearance (+ one cell)") {
  // The gap starts at an x no grid line falls on. Narrower than 2c: every centre in the gap is
  // closer than c to a jamb. At least 2c + h: a column of centres in it is c clear.
  for (double h : {1.0, 2.0, 3.0})
    for (double c : {4.0, 7.0}) {
      CAPTURE(h);
      CAPTURE(c);
      const Map wide = wall_map(201.3, 2 * c + h + 0.25);
      const FreeSpacePath p = free_space_path(wide, c, h);
      check_polyline(wide, p, c, h);
      // It goes through the gap.
      bool through = false;
      for (const Vec2& q : p.points) through |= q.y > 240 && q.y < 260 && q.x > 201.3 && q.x < 201.3 + 2 * c + h;
      CHECK(through);
      CHECK_FALSE(path_exists(wall_map(201.3, 2 * c - 0.25), c, h));
    }
  // A 12-unit gap: wide enough for the default robot (radius 5) with 1 to spare on each side,
  // not for the default clearance 7.
  const Map twelve = wall_map(150, 12);
  CHECK_FALSE(path_exists(twelve));
  CHECK(path_exists(twelve, 4.0, 1.0));
}

TEST_CASE("free space: an obstacle ring around the goal leaves no path; a gap in it does") {
  CHECK_FALSE(path_exists(ring_map(0)));
  CHECK_FALSE(path_exists(ring_map(0), 1.0, 1.0));
  CHECK_FALSE(path_exists(ring_map(2 * 7.0 - 1)));  // a gap too narrow for the clearance
  const Map open = ring_map(20);
  check_polyline(open, free_space_path(open), 7.0, 2.0);
  // The goal inside the ring is reached through the gap in the top side (y = 280..290).
  const FreeSpacePath p = free_space_path(open);
  bool through = false;
  for (const Vec2& q : p.points) through |= q.y > 280 && q.y < 290 && q.x > 240 && q.x < 260;
  CHECK(through);
}

TEST_CASE("free space: a diagonal chain of blocked cells, touching only at corners, still blocks") {
  // 100 x 100 map, cells of 10: a thin wall along x + y = 100 blocks exactly the cells with
  // i + j = 9 (their centres are on it; the next ones are 10 / sqrt(2) - 0.5 > 3 away).
  Map m;
  m.width = m.height = 100;
  m.start = {10, 10};
  m.goal = {90, 90};
  m.obstacles.push_back(Shape::rect({50, 50}, 140, 1, -45));
  CHECK_FALSE(path_exists(m, 3.0, 10.0));  // a diagonal step between the chain's cells would cut a corner
  CHECK_FALSE(path_exists(m, 3.0, 2.0));
  m.obstacles[0] = Shape::rect({50, 50}, 100, 1, -45);  // shorter: gaps at both ends
  CHECK(path_exists(m, 3.0, 2.0));
}

TEST_CASE("free space: moving obstacles are ignored; start and goal must be clear themselves") {
  Map m = open_map();
  DynamicObstacle car;  // a moving wall across the map, at rest position blocking everything
  car.shape = Shape::rect({250, 250}, 500, 20);
  car.velocity = {0, 0};
  m.dynamic.push_back(car);
  CHECK(path_exists(m));

  Map near_edge = open_map();
  near_edge.start = {6, 6};  // valid (5 from the edges), but not 7 clear
  CHECK_FALSE(path_exists(near_edge));
  CHECK(path_exists(near_edge, 6.0));
  Map near_obstacle = open_map();
  near_obstacle.obstacles.push_back(Shape::circle({450, 420}, 24));  // the goal is 6 from it
  CHECK_FALSE(path_exists(near_obstacle));
  CHECK(path_exists(near_obstacle, 6.0));
}

TEST_CASE("free space: bad arguments throw, naming them") {
  const Map m = open_map();
  for (double bad : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    CHECK(error_of([&] { path_exists(m, bad, 2.0); }).rfind("clearance: ", 0) == 0);
    CHECK(error_of([&] { free_space_path(m, 7.0, bad); }).rfind("resolution: ", 0) == 0);
  }
  CHECK(error_of([&] { path_exists(m, 7.0, 0.01); }).find("coarser resolution") != std::string::npos);
  Map invalid = open_map();
  invalid.obstacles.push_back(Shape::circle({12, 12}, 3));  // on the start
  CHECK(error_of([&] { path_exists(invalid); }).rfind("start: within 5 of obstacles[0]", 0) == 0);
}

TEST_CASE("random_map with ensure_path: a path, the same map for the same seed, on any thread") {
  RandomMapOptions o;
  o.num_obstacles = 80;  // dense: about half of the first draws have no path
  RandomMapOptions off = o;
  off.ensure_path = false;
  int changed = 0;
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    const Map a = random_map(seed, o);
    CHECK(path_exists(a, o.path_clearance, o.path_resolution));
    CHECK(same_map(a, random_map(seed, o)));
    CHECK(a.obstacles.size() == 80);
    // A seed whose first draw has a path keeps its map; the others get a new one.
    const Map first = random_map(seed, off);
    if (path_exists(first)) {
      CHECK(same_map(a, first));
    } else {
      CHECK_FALSE(same_map(a, first));
      ++changed;
    }
  }
  CHECK(changed >= 10);  // 80 obstacles block many first draws (seeds 0, 3, 4, 5, ...)
  // With the default options seed 4's first draw has no path (the start is walled in).
  CHECK_FALSE(path_exists(random_map(4, off)));
  // Maps drawn on two threads equal those drawn on one.
  std::vector<Map> serial, parallel(16);
  for (int s = 0; s < 16; ++s) serial.push_back(random_map(static_cast<std::uint64_t>(s), o));
#pragma omp parallel for num_threads(2) schedule(static, 1)
  for (int s = 0; s < 16; ++s) parallel[s] = random_map(static_cast<std::uint64_t>(s), o);
  for (int s = 0; s < 16; ++s) CHECK(same_map(serial[s], parallel[s]));
}

TEST_CASE("random_map with ensure_path: gives up with an error naming the options") {
  // A 30-high corridor: every obstacle (at least 20 across) blocks a path 12 clear of the edges.
  RandomMapOptions o;
  o.width = 500;
  o.height = 30;
  o.start = {12, 15};
  o.goal = {488, 15};
  o.min_size = 20;
  o.max_size = 28;
  o.num_obstacles = 5;
  o.free_radius = 5;
  o.path_clearance = 12;
  const std::string e = error_of([&] { random_map(1, o); });
  CHECK(e.rfind("ensure_path: none of 100 maps drawn for seed 1", 0) == 0);
  CHECK(e.find("path_clearance 12") != std::string::npos);
  CHECK(e.find("num_obstacles 5") != std::string::npos);
  o.ensure_path = false;
  CHECK(random_map(1, o).obstacles.size() == 5);

  RandomMapOptions near;
  near.start = {6, 6};
  CHECK(error_of([&] { random_map(1, near); }).rfind("path_clearance: start is 6 from the map edge", 0) == 0);
  near.path_clearance = 6;
  CHECK_NOTHROW(random_map(1, near));
  RandomMapOptions bad;
  bad.path_clearance = std::nan("");
  CHECK(error_of([&] { random_map(1, bad); }).rfind("path_clearance: ", 0) == 0);
  bad.path_clearance = 7;
  bad.path_resolution = 0;
  CHECK(error_of([&] { random_map(1, bad); }).rfind("path_resolution: ", 0) == 0);
}

namespace {
// Least distance from the polyline to the obstacles' outlines (exact for the rectangles
// and circles used here), sampled finely along every segment.
double least_clearance(const Map& m, const Polygon& path) {
  double least = HUGE_VAL;
  for (std::size_t k = 0; k + 1 < path.size(); ++k)
    for (int t = 0; t <= 200; ++t) {
      const Vec2 p = path[k] + (t / 200.0) * (path[k + 1] - path[k]);
      for (const Shape& s : m.obstacles) least = std::min(least, s.distance_to(p));
    }
  return least;
}
}  // namespace

TEST_CASE("shortest_free_path: inflation 0 is the plain shortest path; inflation keeps away from obstacles") {
  // One disc of radius 40 between start and goal: the plain path hugs it at the clearance.
  Map m = open_map();
  m.start = {50, 250};
  m.goal = {450, 250};
  m.obstacles.push_back(Shape::circle({250, 250}, 40));
  const double clearance = 10, h = 2;
  const FreeSpacePath plain = shortest_free_path(m, clearance, h);
  const FreeSpacePath zero = shortest_free_path(m, clearance, h, 0.0, 4.0);
  const FreeSpacePath no_weight = shortest_free_path(m, clearance, h, 30.0, 0.0);
  REQUIRE(plain.exists);
  REQUIRE(zero.points.size() == plain.points.size());
  for (std::size_t k = 0; k < plain.points.size(); ++k) {
    CHECK(zero.points[k].x == plain.points[k].x);
    CHECK(zero.points[k].y == plain.points[k].y);
    CHECK(no_weight.points[k].x == plain.points[k].x);
  }
  const double plain_least = least_clearance(m, plain.points);
  CHECK(plain_least >= clearance - 1e-9);
  CHECK(plain_least <= clearance + h);  // taut around the disc

  const FreeSpacePath wide = shortest_free_path(m, clearance, h, 30.0, 4.0);
  REQUIRE(wide.exists);
  // The penalty (1 + 4 f^2) makes the detour worth it: well clear of the band's inner edge.
  CHECK(least_clearance(m, wide.points) > clearance + 10);
  for (std::size_t k = 0; k + 1 < wide.points.size(); ++k)
    CHECK(segment_clear(m, wide.points[k], wide.points[k + 1], clearance));
  // Still a short path: not longer than a half circle around the band.
  double len = 0;
  for (std::size_t k = 0; k + 1 < wide.points.size(); ++k) len += norm(wide.points[k + 1] - wide.points[k]);
  CHECK(len < 300 + 3.1416 * 80);
}

TEST_CASE("shortest_free_path: inflated, a path through a gap passes its middle") {
  // A wall across y = 240..260 with a gap x in [200, 260]; start and goal to the gap's left.
  Map m = wall_map(200, 60);
  m.start = {100, 100};
  m.goal = {100, 400};
  const double clearance = 5, h = 2;
  auto crossing_x = [&](const Polygon& p) -> double {
    for (std::size_t k = 0; k + 1 < p.size(); ++k)
      if ((p[k].y - 250) * (p[k + 1].y - 250) <= 0 && p[k].y != p[k + 1].y)
        return p[k].x + (250 - p[k].y) / (p[k + 1].y - p[k].y) * (p[k + 1].x - p[k].x);
    return NAN;
  };
  const double plain_x = crossing_x(shortest_free_path(m, clearance, h).points);
  const double wide_x = crossing_x(shortest_free_path(m, clearance, h, 30.0, 4.0).points);
  CHECK(plain_x <= 200 + clearance + h);       // cuts the corner nearest to start and goal
  CHECK(std::abs(wide_x - 230) <= 8);  // near the gap's middle (30 from either side)
  CHECK(wide_x > plain_x + 15);
  MESSAGE("crossings: plain " << plain_x << ", inflated " << wide_x);
}

TEST_CASE("shortest_free_path: bad inflation arguments throw, naming them") {
  const Map m = open_map();
  for (double bad : {-1.0, double(NAN), double(HUGE_VAL)}) {
    CHECK_THROWS_WITH_AS(shortest_free_path(m, 5, 2, bad, 4), doctest::Contains("inflation:"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(shortest_free_path(m, 5, 2, 10, bad), doctest::Contains("inflation_weight:"),
                         std::invalid_argument);
  }
}
