#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "iaofc/sim/random_map.hpp"
#include "iaofc/sim/world.hpp"

using namespace iaofc::sim;

namespace {
const double kPi = 3.14159265358979323846;

Map open_map() {
  Map m;
  m.name = "test";
  return m;
}
}  // namespace

TEST_CASE("rays against hand-computed geometry") {
  Map m = open_map();
  m.obstacles.push_back(Shape::rect({205, 250}, 10, 200));   // wall face at x = 200
  m.obstacles.push_back(Shape::rect({100, 310}, 150, 20));   // wall face at y = 300
  m.obstacles.push_back(Shape::circle({100, 120}, 20));      // circle below
  World w(m);
  RobotConfig robot;

  // Front ray from the rim (105, 250) to the wall at x = 200.
  const RayReadings r = w.sense({100, 250, 0}, robot);
  CHECK(r.range[kRayFront] == doctest::Approx(95.0 / 100).epsilon(1e-5));
  CHECK(r.obstacle[kRayFront] == 0);
  // Left ray at +45 degrees from the rim (5 along it) hits y = 300 after 50 sqrt2 - 5.
  const double left = (300 - 250) * std::sqrt(2.0) - 5;
  CHECK(r.range[kRayLeft] == doctest::Approx(left / 100).epsilon(1e-5));
  CHECK(r.obstacle[kRayLeft] == 1);
  // Right ray at -45 degrees: reaches x = 200 at y = 155 (outside the 100-range? 95 * sqrt2 > 100).
  CHECK(r.range[kRayRight] == 1.0);
  CHECK(r.obstacle[kRayRight] == kNoObstacle);

  // Facing down towards the circle: rim at y = 245 - ... from (100, 200): rim (100, 195),
  // circle top at y = 140: 55 units.
  const RayReadings d = w.sense({100, 200, -kPi / 2}, robot);
  CHECK(d.range[kRayFront] == doctest::Approx(0.55).epsilon(1e-5));
  CHECK(d.obstacle[kRayFront] == 2);
  // Circle hit off-centre: ray along y = 130 from x = 40 hits x = 100 - sqrt(20^2 - 10^2).
  const RayHit h = w.cast_ray({40, 130}, 0, 100);
  CHECK(h.distance == doctest::Approx(60 - std::sqrt(300.0)).epsilon(1e-5));
  // The map boundary (chain loop) is hit from the inside.
  const RayHit b = w.cast_ray({450, 50}, 0, 100);
  CHECK(b.obstacle == kBoundaryId);
  CHECK(b.distance == doctest::Approx(50).epsilon(1e-5));
}

TEST_CASE("rays of any finite length are clipped to the map before Box2D sees them") {
  // Found by tests/python/test_fuzz_boundaries.py: ray_range=1e300 made the ray's far end
  // overflow to a float infinity, and Box2D's polygon ray cast aborted the process on the NaN.
  Map m = open_map();
  m.obstacles.push_back(Shape::rect({205, 250}, 10, 200));
  DynamicObstacle car;
  car.shape = Shape::rect({100, 400}, 40, 20);
  car.velocity = {20, 0};
  m.dynamic.push_back(car);
  World w(m);
  for (double range : {1e3, 1e39, 1e300, 1.7e308}) {
    const RayHit h = w.cast_ray({100, 250}, 0, range);  // the wall face at x = 200
    CHECK(h.obstacle == 0);
    CHECK(h.distance == doctest::Approx(100).epsilon(1e-5));
    const RayHit c = w.cast_ray({100, 250}, kPi / 2, range);  // the car's bottom at y = 390
    CHECK(c.obstacle == kDynamicIdBase);
    CHECK(c.distance == doctest::Approx(140).epsilon(1e-5));
    const RayHit b = w.cast_ray({100, 250}, kPi, range);  // the map edge at x = 0
    CHECK(b.obstacle == kBoundaryId);
    CHECK(b.distance == doctest::Approx(100).epsilon(1e-5));
  }
  // From far outside the map: nothing to see, nothing for Box2D.
  const RayHit out = w.cast_ray({1e300, -1e300}, 1.0, 1e300);
  CHECK(out.obstacle == kNoObstacle);
  CHECK(out.distance == 1e300);
  CHECK_THROWS_AS(w.cast_ray({NAN, 250}, 0, 10), std::invalid_argument);
  CHECK_THROWS_AS(w.cast_ray({100, 250}, INFINITY, 10), std::invalid_argument);
  CHECK_THROWS_AS(w.cast_ray({100, 250}, 0, INFINITY), std::invalid_argument);
  CHECK_THROWS_AS(w.cast_ray({100, 250}, 0, 0), std::invalid_argument);
  RobotConfig robot;
  robot.ray_range = 1e300;
  const RayReadings r = w.sense({100, 250, 0}, robot);
  CHECK(r.obstacle[kRayFront] == 0);
  CHECK(r.range[kRayFront] == doctest::Approx(95.0 / 1e300).epsilon(1e-5));
}

TEST_CASE("disc collision and clearance") {
  Map m = open_map();
  m.obstacles.push_back(Shape::rect({205, 250}, 10, 200));
  m.obstacles.push_back(Shape::polygon({{300, 100}, {400, 100}, {400, 200}, {380, 200}, {380, 120}, {320, 120}, {320, 200}, {300, 200}}));
  World w(m);
  CHECK(!w.disc_collides({150, 250}, 5));
  CHECK(w.disc_collides({196, 250}, 5));
  CHECK(!w.disc_collides({194, 250}, 5));
  CHECK(w.disc_collides({3, 250}, 5));  // leaves the map
  CHECK(w.clearance({150, 250}, 5) == doctest::Approx(45).epsilon(1e-5));
  CHECK(w.clearance({100, 30}, 5) == doctest::Approx(25));  // the map edge is nearest
  // Inside the U's notch (concave polygon): free, 15 from the arms' inner faces.
  CHECK(!w.disc_collides({350, 160}, 5));
  CHECK(w.clearance({350, 160}, 5) == doctest::Approx(25).epsilon(1e-5));
  CHECK(w.disc_collides({350, 116}, 5));
  // Far from everything: the expanding search still finds the exact distance.
  Map lone = open_map();
  lone.obstacles.push_back(Shape::circle({400, 250}, 10));
  World wl(lone);
  CHECK(wl.clearance({250, 250}, 5) == doctest::Approx(135).epsilon(1e-5));
}

TEST_CASE("swept collision catches a thin wall at full speed and large steps") {
  Map m = open_map();
  m.obstacles.push_back(Shape::rect({300, 250}, 0.2, 100));  // 0.2 units thick
  World w(m);
  RobotConfig robot;
  // 30 units/s for dt = 1 s: the disc jumps 30 units, well past the wall.
  robot.dt = 1.0;
  const double hit = w.sweep_collides({280, 250, 0}, 30, 0, robot);
  REQUIRE(hit >= 0);
  const Pose at = integrate_unicycle({280, 250, 0}, 30, 0, hit * robot.dt);
  CHECK(at.x + robot.radius >= 299.9);
  CHECK(at.x <= 300.0);
  // Not touching: no collision.
  CHECK(w.sweep_collides({200, 250, 0}, 30, 0, robot) < 0);
}

TEST_CASE("moving car: poses follow the motion, rays and sweeps see it") {
  Map m = open_map();
  DynamicObstacle car;
  car.shape = Shape::rect({100, 250}, 40, 20);
  car.velocity = {20, 0};
  m.dynamic.push_back(car);
  World w(m);
  w.set_time(2.0);
  CHECK(w.dynamic_pose(0).x == doctest::Approx(140));
  // Ray from (200, 250) pointing left hits the car's right face at x = 160.
  RayHit h = w.cast_ray({200, 250}, kPi, 100);
  CHECK(h.obstacle == kDynamicIdBase);
  CHECK(h.distance == doctest::Approx(40).epsilon(1e-5));
  w.reset();
  CHECK(w.dynamic_pose(0).x == doctest::Approx(100));
  h = w.cast_ray({200, 250}, kPi, 100);
  CHECK(h.distance == doctest::Approx(80).epsilon(1e-5));
  // A robot standing still in the car's path is hit during the period in which the gap
  // closes, even with a long period (the car moves 20 units per second).
  RobotConfig robot;
  robot.dt = 2.0;
  w.set_time(0.0);
  const double hit = w.sweep_collides({150, 250, kPi / 2}, 0, 0, robot);
  REQUIRE(hit >= 0);
  CHECK(hit * 2.0 >= (150 - 5 - 120) / 20.0 - 0.1);
  CHECK(hit * 2.0 <= (150 - 5 - 120) / 20.0 + 0.2);
  CHECK(w.time() == 0.0);  // the sweep leaves the world where it was
  // A crossing car that passes the robot's lane between two samples is still caught:
  // robot crossing y = 250 upwards while the car sweeps through x = 150.
  Map cross = open_map();
  DynamicObstacle fast;
  fast.shape = Shape::rect({60, 250}, 40, 20);
  fast.velocity = {200, 0};  // 20 units a 0.1 s step
  cross.dynamic.push_back(fast);
  World wc(cross);
  RobotConfig r2;
  wc.set_time(0.4);  // car at x = 140 (spans 120..160)
  CHECK(wc.sweep_collides({150, 236, kPi / 2}, 30, 0, r2) >= 0);
}

TEST_CASE("World rejects invalid maps before Box2D sees them") {
  Map m = open_map();
  m.obstacles.push_back(Shape::polygon({{100, 100}, {200, 200}, {200, 100}, {100, 200}}));
  CHECK_THROWS_WITH_AS(World{m}, doctest::Contains("obstacles[0].points: self-intersecting"), std::invalid_argument);
  Map n = open_map();
  n.obstacles.push_back(Shape::polygon({{100, 100}, {NAN, 200}, {200, 100}}));
  CHECK_THROWS_AS(World{n}, std::invalid_argument);
  Map big = open_map();  // a 40-vertex concave star goes through decomposition
  Polygon star;
  for (int k = 0; k < 40; ++k) {
    const double r = k % 2 ? 20 : 40, a = 2 * kPi * k / 40;
    star.push_back({250 + r * std::cos(a), 250 + r * std::sin(a)});
  }
  big.obstacles.push_back(Shape::polygon(star));
  World wb(big);
  CHECK(wb.disc_collides({250, 250}, 5));
  CHECK(!wb.disc_collides({250, 310}, 5));
}

TEST_CASE("disc overlap agrees with the distance to the original (concave) shapes") {
  // Independent reference: Shape::distance_to on the undecomposed polygons, circles, rects.
  RandomMapOptions o;
  o.num_obstacles = 25;
  o.concave_fraction = 0.5;
  const Map m = random_map(5, o);
  World w(m);
  std::uint64_t state = 12345;
  auto uniform = [&]() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  int hits = 0;
  for (int k = 0; k < 4000; ++k) {
    const Vec2 c{10 + 480 * uniform(), 10 + 480 * uniform()};
    double d = 1e9;
    for (const Shape& s : m.obstacles) d = std::min(d, s.distance_to(c));
    if (std::abs(d - 5.0) < 1e-6) continue;  // tangent: either answer is right
    const bool expected = d < 5.0;
    CHECK(w.disc_collides(c, 5.0) == expected);
    hits += expected;
    // Clearance (b2Distance on the convex pieces, float) matches the reference distance.
    if (!expected) {
      const double edge = std::min(std::min(c.x, 500 - c.x), std::min(c.y, 500 - c.y));
      CHECK(w.clearance(c, 5.0) == doctest::Approx(std::min(d, edge) - 5.0).epsilon(1e-4).scale(1.0));
    }
  }
  CHECK(hits > 100);
}

TEST_CASE("the sweep's end pose is the arc integrated to the fraction it reports") {
  Map m = open_map();
  m.obstacles.push_back(Shape::rect({300, 250}, 0.2, 100));
  World w(m);
  RobotConfig robot;
  robot.dt = 1.0;
  for (const double omega : {0.0, 0.3, -1.5}) {
    const Pose q{280, 250, 0.2};
    Pose end;
    const double hit = w.sweep_collides(q, 30, omega, robot, 0.25, &end);
    const Pose ref = integrate_unicycle(q, 30, omega, (hit < 0 ? 1.0 : hit) * robot.dt);
    CHECK(end.x == ref.x);  // the same bits: the step uses this pose as the robot's next one
    CHECK(end.y == ref.y);
    CHECK(end.theta == ref.theta);
    // And the same with sin / cos of the heading given.
    const Pose p = integrate_unicycle(q, std::sin(q.theta), std::cos(q.theta), 30, omega, 0.37);
    const Pose r = integrate_unicycle(q, 30, omega, 0.37);
    CHECK(p.x == r.x);
    CHECK(p.y == r.y);
  }
}

TEST_CASE("World places path-following obstacles exactly where DynamicObstacle::displacement says") {
  // World keeps each obstacle's Motion (segment lengths measured once); a Motion built per
  // call (displacement) must give the same bits, and both the hand-computed positions.
  for (const MotionMode mode : {MotionMode::Once, MotionMode::Bounce, MotionMode::Loop}) {
    Map m = open_map();
    DynamicObstacle d;
    d.shape = Shape::circle({100, 100}, 5);
    d.mode = mode;
    d.waypoints = {{200, 100}, {200, 250}};  // 100 then 150 units; closing 180.28
    d.speed = 50;
    m.dynamic.push_back(d);
    World w(m);
    for (const double t : {0.0, 1.0, 2.5, 4.0, 5.5, 7.3, 11.0}) {
      w.set_time(t);
      const Vec2 expect = Vec2{100, 100} + d.displacement(t);
      CHECK(w.dynamic_pose(0).x == expect.x);
      CHECK(w.dynamic_pose(0).y == expect.y);
    }
    w.set_time(1.0);  // 50 units along the first segment
    CHECK(w.dynamic_pose(0).x == doctest::Approx(150));
    CHECK(w.dynamic_pose(0).y == doctest::Approx(100));
    w.set_time(4.0);  // 200 units: 100 along the second segment
    CHECK(w.dynamic_pose(0).x == doctest::Approx(200));
    CHECK(w.dynamic_pose(0).y == doctest::Approx(200));
    w.set_time(7.3);  // 365 units
    if (mode == MotionMode::Once) CHECK(w.dynamic_pose(0).y == doctest::Approx(250));  // stopped at the end
    if (mode == MotionMode::Bounce) CHECK(w.dynamic_pose(0).y == doctest::Approx(250 - 115));  // 500 - 365 = 135 along the path: (200, 135)
    if (mode == MotionMode::Loop) {  // 365 - 250 = 115 along the closing segment (200, 250) -> (100, 100)
      const double L = std::hypot(100.0, 150.0);
      CHECK(w.dynamic_pose(0).x == doctest::Approx(200 - 100 * 115 / L));
      CHECK(w.dynamic_pose(0).y == doctest::Approx(250 - 150 * 115 / L));
    }
  }
}

TEST_CASE("clearance is the distance to the nearest obstacle or edge (against every shape in double)") {
  // The search skips fixtures that cannot be the nearest; the reference measures all of them.
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Map m = random_map(seed);
    World w(m);
    std::uint64_t z = seed * 0x9E3779B97F4A7C15ull;
    auto uniform = [&](double hi) {
      z ^= z << 13, z ^= z >> 7, z ^= z << 17;
      return static_cast<double>(z >> 11) / 9007199254740992.0 * hi;
    };
    for (int k = 0; k < 400; ++k) {
      const Vec2 c{uniform(m.width), uniform(m.height)};
      const double r = k % 2 ? 5.0 : 0.5;
      double ref = std::min(std::min(c.x, m.width - c.x), std::min(c.y, m.height - c.y)) - r;
      for (const Shape& s : m.obstacles) ref = std::min(ref, std::max(0.0, s.distance_to(c) - r));
      CHECK(w.clearance(c, r) == doctest::Approx(ref).epsilon(1e-3).scale(1));
    }
  }
}
