#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "iaofc/sim/geometry.hpp"
#include "iaofc/sim/map.hpp"
#include "iaofc/sim/random_map.hpp"
#include "iaofc/sim/robot.hpp"

using namespace iaofc::sim;

namespace {
void check_decomposition(const Polygon& p) {
  const auto pieces = convex_decomposition(p);
  double area = 0.0;
  for (const Polygon& q : pieces) {
    CHECK(q.size() >= 3);
    CHECK(q.size() <= 8);
    CHECK(is_convex_ccw(q));
    area += signed_area(q);
    // Every piece lies inside the polygon: its centroid does.
    CHECK(point_in_polygon(centroid(q), p));
  }
  CHECK(area == doctest::Approx(std::abs(signed_area(p))).epsilon(1e-12));
}

// Right-hand side of the unicycle ODE, integrated with classical RK4 as an independent
// reference for the closed-form arc.
Pose rk4(Pose q, double v, double w, double t, int n) {
  const double h = t / n;
  auto f = [&](const Pose& s) { return Pose{v * std::cos(s.theta), v * std::sin(s.theta), w}; };
  for (int i = 0; i < n; ++i) {
    const Pose k1 = f(q);
    const Pose k2 = f({q.x + 0.5 * h * k1.x, q.y + 0.5 * h * k1.y, q.theta + 0.5 * h * k1.theta});
    const Pose k3 = f({q.x + 0.5 * h * k2.x, q.y + 0.5 * h * k2.y, q.theta + 0.5 * h * k2.theta});
    const Pose k4 = f({q.x + h * k3.x, q.y + h * k3.y, q.theta + h * k3.theta});
    q.x += h / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x);
    q.y += h / 6 * (k1.y + 2 * k2.y + 2 * k3.y + k4.y);
    q.theta += h / 6 * (k1.theta + 2 * k2.theta + 2 * k3.theta + k4.theta);
  }
  return q;
}
}  // namespace

TEST_CASE("unicycle arc matches RK4 and closed-form special cases") {
  const Pose q0{10, 20, 0.3};
  for (double w : {-2.0, -0.5, 0.0, 1e-12, 0.7, 2.0}) {
    const Pose a = integrate_unicycle(q0, 30, w, 0.1);
    const Pose b = rk4(q0, 30, w, 0.1, 1000);
    CHECK(a.x == doctest::Approx(b.x).epsilon(1e-10));
    CHECK(a.y == doctest::Approx(b.y).epsilon(1e-10));
    CHECK(a.theta == doctest::Approx(b.theta).epsilon(1e-12));
  }
  // A full circle returns to the start; half a circle is a diameter 2 v / w away.
  const double pi = 3.14159265358979323846;
  const Pose full = integrate_unicycle({0, 0, 0}, 10, 1, 2 * pi);
  CHECK(std::abs(full.x) < 1e-9);
  CHECK(std::abs(full.y) < 1e-9);
  const Pose half = integrate_unicycle({0, 0, 0}, 10, 1, pi);
  CHECK(half.x == doctest::Approx(0).epsilon(1e-9));
  CHECK(half.y == doctest::Approx(20));
  // Straight line.
  const Pose line = integrate_unicycle({1, 2, pi / 2}, 5, 0, 2);
  CHECK(line.x == doctest::Approx(1));
  CHECK(line.y == doctest::Approx(12));
}

TEST_CASE("wrap_angle maps angles into -pi .. pi") {
  const double pi = 3.14159265358979323846;
  CHECK(wrap_angle(3 * pi / 2) == doctest::Approx(-pi / 2));
  CHECK(wrap_angle(-3 * pi / 2) == doctest::Approx(pi / 2));
  CHECK(wrap_angle(0.25) == doctest::Approx(0.25));
}

TEST_CASE("polygon checks name the problem") {
  CHECK(polygon_problem({{0, 0}, {10, 0}, {10, 10}, {0, 10}}).empty());
  CHECK(polygon_problem({{0, 0}, {10, 0}}).find("at least 3") != std::string::npos);
  CHECK(polygon_problem({{0, 0}, {10, 10}, {10, 0}, {0, 10}}).find("self-intersecting") != std::string::npos);
  CHECK(polygon_problem({{0, 0}, {NAN, 0}, {10, 10}}).find("not finite") != std::string::npos);
  CHECK(!polygon_problem({{0, 0}, {10, 0}, {20, 0}}).empty());
  CHECK(polygon_problem({{0, 0}, {10, 0}, {20, 1e-5}}).find("zero area") != std::string::npos);
  CHECK(polygon_problem({{0, 0}, {10, 0}, {10, 0}, {0, 10}}).find("closer") != std::string::npos);
  CHECK(polygon_problem({{0, 0}, {10, 0}, {5, 0}, {5, 5}}).find("self-intersecting") != std::string::npos);
  CHECK_THROWS_AS(convex_decomposition({{0, 0}, {10, 10}, {10, 0}, {0, 10}}), std::invalid_argument);
  // Found by tests/python/test_fuzz_boundaries.py: a 200000-point polygon hung the loader (the
  // simplicity check is quadratic, the decomposition worse). Refused before any of it.
  Polygon ring;
  for (int k = 0; k < 200000; ++k)
    ring.push_back({250 + 200 * std::cos(k * 2 * 3.14159265358979 / 200000), 250 + 200 * std::sin(k * 2 * 3.14159265358979 / 200000)});
  CHECK(polygon_problem(ring) == "has 200000 points, at most 1000 are allowed");
  ring.resize(kMaxPolygonPoints + 1);
  CHECK(polygon_problem(ring).find("at most 1000") != std::string::npos);
}

TEST_CASE("convex decomposition of concave polygons") {
  // L shape, clockwise (any winding is accepted).
  check_decomposition({{0, 0}, {0, 30}, {10, 30}, {10, 10}, {30, 10}, {30, 0}});
  // U shape.
  check_decomposition({{0, 0}, {30, 0}, {30, 30}, {20, 30}, {20, 10}, {10, 10}, {10, 30}, {0, 30}});
  // A comb with 5 teeth (22 vertices).
  Polygon comb{{0, 0}, {50, 0}};
  for (int k = 4; k >= 0; --k) {
    comb.push_back({10.0 * k + 10, 20});
    comb.push_back({10.0 * k + 5, 20});
    comb.push_back({10.0 * k + 5, 5});
    comb.push_back({10.0 * k, 5});
  }
  comb.pop_back();
  comb.push_back({0, 20});
  REQUIRE(polygon_problem(comb).empty());
  check_decomposition(comb);
  // A convex 20-gon must be split into pieces of at most 8 vertices.
  Polygon circle;
  for (int k = 0; k < 20; ++k) circle.push_back({50 + 40 * std::cos(k * 0.314159), 50 + 40 * std::sin(k * 0.314159)});
  const auto pieces = convex_decomposition(circle);
  CHECK(pieces.size() >= 3);
  check_decomposition(circle);
  // Collinear points are removed; a square with midpoints stays one piece.
  CHECK(convex_decomposition({{0, 0}, {5, 0}, {10, 0}, {10, 10}, {0, 10}}).size() == 1);
}

TEST_CASE("distances and rectangle corners") {
  CHECK(point_segment_distance({5, 5}, {0, 0}, {10, 0}) == doctest::Approx(5));
  CHECK(point_segment_distance({-3, 4}, {0, 0}, {10, 0}) == doctest::Approx(5));
  const Polygon sq{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  CHECK(point_polygon_distance({5, 5}, sq) == 0.0);
  CHECK(point_polygon_distance({13, 14}, sq) == doctest::Approx(5));
  const Polygon r = rect_corners({0, 0}, 4, 2, 3.14159265358979323846 / 2);
  CHECK(signed_area(r) == doctest::Approx(8));
  CHECK(r[0].x == doctest::Approx(1));   // (-2, -1) rotated by 90 degrees -> (1, -2)
  CHECK(r[0].y == doctest::Approx(-2));
}

TEST_CASE("dynamic obstacle motion modes") {
  DynamicObstacle d;
  d.shape = Shape::rect({100, 100}, 40, 20);
  d.mode = MotionMode::Velocity;
  d.velocity = {20, 0};
  CHECK(d.displacement(2.0).x == doctest::Approx(40));
  d.mode = MotionMode::Bounce;
  d.waypoints = {{200, 100}};
  d.speed = 20;
  CHECK(d.displacement(2.5).x == doctest::Approx(50));
  CHECK(d.displacement(7.5).x == doctest::Approx(50));   // 150 along: back at 50
  CHECK(d.displacement(10.0).x == doctest::Approx(0));
  d.mode = MotionMode::Once;
  CHECK(d.displacement(100.0).x == doctest::Approx(100));
  d.mode = MotionMode::Loop;
  d.waypoints = {{200, 100}, {200, 200}};
  // Loop of 100 + 100 + 141.42...; at 250 along we are on the closing diagonal.
  const Vec2 p = d.displacement(250.0 / 20);
  CHECK(p.x == doctest::Approx(100 - 50 / std::sqrt(2.0)));
  CHECK(p.y == doctest::Approx(100 - 50 / std::sqrt(2.0)));
}

TEST_CASE("map validation names the JSON path of the first problem") {
  auto msg = [](const Map& m) {
    try {
      validate_map(m);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  Map ok;
  ok.obstacles.push_back(Shape::circle({250, 250}, 30));
  CHECK(msg(ok).empty());
  Map m = ok;
  m.obstacles.push_back(Shape::polygon({{100, 100}, {200, 200}, {200, 100}, {100, 200}}));
  CHECK(msg(m).rfind("obstacles[1].points: self-intersecting", 0) == 0);
  m = ok;
  m.obstacles.push_back(Shape::circle({12, 12}, 10));
  CHECK(msg(m).rfind("start: within 5 of obstacles[1]", 0) == 0);
  m = ok;
  m.obstacles.push_back(Shape::circle({300, 300}, -1));
  CHECK(msg(m).rfind("obstacles[1].radius:", 0) == 0);
  m = ok;
  m.obstacles.push_back(Shape::rect({300, 300}, NAN, 5));
  CHECK(msg(m).rfind("obstacles[1].size:", 0) == 0);
  m = ok;
  m.obstacles.push_back(Shape::rect({495, 300}, 40, 5));
  CHECK(msg(m).find("outside the map") != std::string::npos);
  m = ok;
  m.goal = {600, 100};
  CHECK(msg(m).rfind("goal:", 0) == 0);
  m = ok;
  DynamicObstacle d;
  d.shape = Shape::rect({445, 445}, 40, 20);
  m.dynamic.push_back(d);
  CHECK(msg(m).rfind("goal: within 5 of dynamic[0]", 0) == 0);
  m = ok;
  d.shape = Shape::rect({300, 100}, 40, 20);
  d.mode = MotionMode::Bounce;
  d.speed = 20;
  m.dynamic.push_back(d);
  CHECK(msg(m).rfind("dynamic[0].waypoints: needs at least 1", 0) == 0);
}

TEST_CASE("random maps are valid, seeded and keep start and goal free") {
  RandomMapOptions o;
  o.num_obstacles = 20;
  o.num_dynamic = 1;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const Map a = random_map(seed, o);
    CHECK_NOTHROW(validate_map(a));
    CHECK(a.obstacles.size() == 20);
    for (const Shape& s : a.obstacles) {
      CHECK(s.distance_to(a.start) >= o.free_radius);
      CHECK(s.distance_to(a.goal) >= o.free_radius);
    }
    const Map b = random_map(seed, o);
    REQUIRE(b.obstacles.size() == a.obstacles.size());
    CHECK(b.obstacles[5].reference_point().x == a.obstacles[5].reference_point().x);
    CHECK(b.obstacles[5].points.size() == a.obstacles[5].points.size());
  }
  CHECK(random_map(1, o).obstacles[0].reference_point().x != random_map(2, o).obstacles[0].reference_point().x);
}
