// World's fast paths against their references, bit for bit: the rays and box queries over the
// flat copy of Box2D's static tree against Box2D's own b2World::RayCast / QueryAABB
// (World::set_box2d_queries), and the warm-started clearance (ClearanceHint) against the plain
// expanding search.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "iaofc/sim/random_map.hpp"
#include "iaofc/sim/world.hpp"

using namespace iaofc::sim;

namespace {
const double kPi = 3.14159265358979323846;

struct Rng {
  std::uint64_t z;
  double uniform(double lo, double hi) {
    z ^= z << 13, z ^= z >> 7, z ^= z << 17;
    return lo + static_cast<double>(z >> 11) / 9007199254740992.0 * (hi - lo);
  }
};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Maps with the cases that matter: random convex and concave obstacles with moving ones,
// obstacles that touch each other and the map edge (ties between fixtures), and a metre-scale
// map of small cylinders (BARN-like: World scale 50 / side, not 0.1).
std::vector<Map> test_maps() {
  std::vector<Map> maps;
  for (std::uint64_t seed : {1u, 2u, 7u}) {
    RandomMapOptions o;
    o.num_dynamic = seed == 7u ? 0 : 3;
    o.num_obstacles = seed == 2u ? 30 : 15;
    maps.push_back(random_map(seed, o));
  }
  {  // more than FlatTree's leaf-scan limit (64 leaves): the rays descend the tree
    RandomMapOptions o;
    o.num_obstacles = 90;
    o.num_dynamic = 2;
    o.ensure_path = false;
    maps.push_back(random_map(11, o));
  }
  Map touch;
  touch.name = "touching";
  touch.obstacles.push_back(Shape::rect({100, 250}, 100, 100));  // shares the edge x = 150 ...
  touch.obstacles.push_back(Shape::rect({200, 250}, 100, 100));  // ... with this one
  touch.obstacles.push_back(Shape::rect({250, 10}, 100, 20));    // touches the bottom edge
  touch.obstacles.push_back(Shape::circle({400, 400}, 30));
  touch.obstacles.push_back(Shape::polygon({{300, 300}, {360, 300}, {360, 360}, {330, 330}, {300, 360}}));  // concave
  DynamicObstacle car;
  car.shape = Shape::rect({50, 450}, 30, 20);
  car.velocity = {15, -10};
  touch.dynamic.push_back(car);
  maps.push_back(touch);
  Map barn;
  barn.name = "cylinders";
  barn.width = 8;
  barn.height = 16;
  barn.start = {1, 1};
  barn.goal = {7, 15};
  barn.start_goal_clearance = 0.3;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 10; ++j)
      if ((i + j) % 3) barn.obstacles.push_back(Shape::circle({1.0 + 1.2 * i, 2.5 + 1.2 * j}, 0.075 + 0.1 * (j % 3)));
  maps.push_back(barn);
  return maps;
}
}  // namespace

TEST_CASE("rays and box queries over the flat tree equal Box2D's own, hit, tie and bit") {
  for (const Map& m : test_maps()) {
    CAPTURE(m.name);
    World fast(m), ref(m);
    ref.set_box2d_queries(true);
    const double side = std::max(m.width, m.height);
    Rng rng{0x9E3779B97F4A7C15ull ^ std::hash<std::string>{}(m.name)};
    RobotConfig robot;
    robot.radius = side / 100;
    robot.ray_range = side / 5;
    int mismatches = 0, hits = 0;
    for (int k = 0; k < 4000; ++k) {
      const double t = rng.uniform(0, 20);
      fast.set_time(t);
      ref.set_time(t);
      // Rays from anywhere (some outside the map), any direction, short to very long; every
      // 4th aimed exactly at an obstacle's vertex or centre (ties between touching pieces).
      Vec2 from{rng.uniform(-0.2 * side, 1.2 * side), rng.uniform(-0.2 * side, 1.2 * side)};
      double angle = rng.uniform(-kPi, kPi);
      if (k % 4 == 0 && !m.obstacles.empty()) {
        const Shape& s = m.obstacles[static_cast<std::size_t>(k / 4) % m.obstacles.size()];
        const Polygon o = s.kind == ShapeKind::Circle ? Polygon{s.center} : s.outline();
        const Vec2 aim = o[static_cast<std::size_t>(k / 8) % o.size()];
        angle = std::atan2(aim.y - from.y, aim.x - from.x);
      }
      const double range = k % 3 == 0 ? side * 10 : robot.ray_range;
      const RayHit a = fast.cast_ray(from, angle, range), b = ref.cast_ray(from, angle, range);
      if (!same_bits(a.distance, b.distance) || a.obstacle != b.obstacle) ++mismatches;
      if (b.obstacle != kNoObstacle) ++hits;
      const Pose q{rng.uniform(0, m.width), rng.uniform(0, m.height), rng.uniform(-kPi, kPi)};
      const RayReadings ra = fast.sense(q, robot), rb = ref.sense(q, robot);
      for (int i = 0; i < kNumRays; ++i)
        if (!same_bits(ra.range[i], rb.range[i]) || ra.obstacle[i] != rb.obstacle[i]) ++mismatches;
      const double r = robot.radius * rng.uniform(0.5, 3);
      if (fast.disc_collides({q.x, q.y}, r) != ref.disc_collides({q.x, q.y}, r)) ++mismatches;
      const double v = rng.uniform(0, side / 10), w = rng.uniform(-2, 2);
      Pose ea, eb;
      const double ha = fast.sweep_collides(q, v, w, robot, 0.25, &ea);
      const double hb = ref.sweep_collides(q, v, w, robot, 0.25, &eb);
      if (!same_bits(ha, hb) || !same_bits(ea.x, eb.x) || !same_bits(ea.y, eb.y)) ++mismatches;
      if (!same_bits(fast.clearance({q.x, q.y}, r), ref.clearance({q.x, q.y}, r))) ++mismatches;
    }
    CHECK(mismatches == 0);
    CHECK(hits > 1000);  // the rays do hit things
  }
}

TEST_CASE("ties: a ray through the corner two touching obstacles share hits the one Box2D reports") {
  const Map m = test_maps()[4];  // "touching": rects meet along x = 150
  World fast(m), ref(m);
  ref.set_box2d_queries(true);
  for (double y0 : {50.0, 150.0, 250.0, 350.0, 450.0}) {
    for (Vec2 corner : {Vec2{150, 200}, Vec2{150, 300}}) {
      const Vec2 from{150, y0};
      if (from.y == corner.y) continue;
      const double angle = std::atan2(corner.y - from.y, corner.x - from.x);
      const RayHit a = fast.cast_ray(from, angle, 1000), b = ref.cast_ray(from, angle, 1000);
      CHECK(same_bits(a.distance, b.distance));
      CHECK(a.obstacle == b.obstacle);
    }
  }
}

TEST_CASE("the warm-started clearance equals the plain search bit for bit") {
  for (const Map& m : test_maps()) {
    CAPTURE(m.name);
    World w(m);
    const double side = std::max(m.width, m.height);
    Rng rng{0xD1B54A32D192ED03ull ^ std::hash<std::string>{}(m.name)};
    const double r = side / 100;
    int mismatches = 0, hinted = 0;
    // Random walks (the stepper's case: steps of up to 1.5 radii, the moving obstacles moving
    // on), jumps across the map (the bound is then loose but valid), radius changes (the hint
    // is then ignored) and poses off the map (negative clearance).
    for (int walk = 0; walk < 40; ++walk) {
      ClearanceHint hint;
      Vec2 c{rng.uniform(0, m.width), rng.uniform(0, m.height)};
      double t = 0;
      for (int k = 0; k < 150; ++k) {
        const double step = k % 37 == 36 ? side : 1.5 * r;
        c.x = std::clamp(c.x + rng.uniform(-step, step), -r, m.width + r);
        c.y = std::clamp(c.y + rng.uniform(-step, step), -r, m.height + r);
        t += 0.1;
        w.set_time(t);
        const double rk = k % 50 == 49 ? 2 * r : r;
        if (hint.valid && hint.radius == rk) ++hinted;
        const double a = w.clearance(c, rk, &hint);
        const double b = w.clearance(c, rk);
        if (!same_bits(a, b)) ++mismatches;
        CHECK(hint.valid);
        CHECK(hint.radius == rk);
      }
    }
    CHECK(mismatches == 0);
    CHECK(hinted > 5000);
  }
}

TEST_CASE("the clearance hint's static part excludes the moving obstacles") {
  Map m;
  m.name = "one car";
  DynamicObstacle car;
  car.shape = Shape::circle({250, 250}, 10);
  m.dynamic.push_back(car);
  World w(m);
  ClearanceHint hint;
  const double c = w.clearance({250, 280}, 5, &hint);
  CHECK(c == doctest::Approx(15).epsilon(1e-5));  // to the car
  CHECK(hint.static_clearance == doctest::Approx(215));  // to the map edge
  // A stale or foreign hint is refused by its radius, not trusted.
  hint.radius = 6;
  CHECK(same_bits(w.clearance({250, 280}, 5, &hint), c));
}

TEST_CASE("sense and sweep with a kept heading sin / cos give the same bits as without") {
  const Map m = test_maps()[0];
  World w(m);
  RobotConfig robot;
  Rng rng{12345};
  int mismatches = 0, reused = 0;
  HeadingTrig trig;  // carried along as the stepper does: sweep -> next sense -> next sweep
  Pose q{250, 250, 0.3};
  for (int k = 0; k < 3000; ++k) {
    if (k % 100 == 0) q = {rng.uniform(20, 480), rng.uniform(20, 480), k % 200 ? rng.uniform(-4, 4) : -0.0};
    if (k % 7 == 3) trig.theta += 1e-3;  // a stale one must be ignored
    reused += trig.of(q.theta);
    const RayReadings a = w.sense(q, robot, &trig), b = w.sense(q, robot);
    for (int i = 0; i < kNumRays; ++i)
      if (!same_bits(a.range[i], b.range[i]) || a.obstacle[i] != b.obstacle[i]) ++mismatches;
    const double v = rng.uniform(0, 30), om = k % 5 ? rng.uniform(-2, 2) : 0.0;
    Pose ea, eb;
    const double ha = w.sweep_collides(q, v, om, robot, 0.25, &ea, &trig);
    const double hb = w.sweep_collides(q, v, om, robot, 0.25, &eb);
    if (!same_bits(ha, hb) || !same_bits(ea.x, eb.x) || !same_bits(ea.y, eb.y) || !same_bits(ea.theta, eb.theta))
      ++mismatches;
    if (trig.valid && (!same_bits(trig.sin, std::sin(ea.theta)) || !same_bits(trig.cos, std::cos(ea.theta))))
      ++mismatches;
    q = ha < 0 ? ea : Pose{250, 250, ea.theta};
  }
  CHECK(mismatches == 0);
  CHECK(reused > 1500);
}
