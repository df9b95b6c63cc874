// The sensor seam, the Jackal's body boxes and the robot presets; the episode with the
// challenge's Jackal (boxes, drive, 720-beam laser) allocates nothing per step (operator new is
// counted in this binary while a flag is set), and so does every native controller kind.
#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <stdexcept>

#include "iaofc/sim/body.hpp"
#include "iaofc/sim/controller_registry.hpp"
#include "iaofc/sim/episode.hpp"
#include "iaofc/sim/laser.hpp"
#include "iaofc/sim/robot_presets.hpp"
#include "iaofc/sim/sensor.hpp"
#include "iaofc/sim/world.hpp"
#include "sim_test_controllers.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace iaofc::sim;

namespace {
Map metre_map() {
  Map m;
  m.name = "metres";
  m.width = m.height = 6.0;
  m.start = {0.5, 3.0};
  m.goal = {5.5, 3.0};
  m.start_goal_clearance = 0.0;
  m.obstacles.push_back(Shape::circle({2.5, 3.6}, 0.1));
  m.obstacles.push_back(Shape::rect({3.5, 2.3}, 0.4, 0.2, 30));
  return m;
}
}  // namespace

TEST_CASE("sensor seam: make_sensor picks the kind; each writes what its parts compute") {
  const Map m = metre_map();
  World w(m);
  RobotConfig r = robot_preset("jackal").options.robot;
  const Pose q{1.0, 3.0, 0.2};
  SensorNoise noise;
  noise.sigma = 0.01;
  SenseStep s;
  s.noise = &noise;
  s.seed = 7;
  s.step = 3;
  s.ray_range = r.ray_range;

  // The laser: the scanner's scan with noise, hit points and sectors, and the whole scan.
  auto laser = make_sensor(r);
  CHECK(std::strcmp(laser->kind(), "laser") == 0);
  CHECK(laser->scan_beams() == 1081);
  CHECK(laser->scan_range() == 30.0);
  Observation obs;
  laser->sense(w, q, s, obs);
  LaserScanner scanner(r);
  LaserScan scan;
  scanner.scan(w.laser_scene(), w, q, scan);
  scanner.apply_noise(scan, noise.sigma * r.ray_range, noise.dropout, 7, 3);
  scanner.hit_points(scan);
  const RayReadings want = scanner.sectors(scan, r.ray_range);
  REQUIRE(obs.scan != nullptr);
  CHECK(obs.scan->range == scan.range);
  for (int i = 0; i < kNumRays; ++i) {
    CHECK(obs.rays.range[i] == want.range[i]);
    CHECK(obs.rays.obstacle[i] == want.obstacle[i]);
  }

  // The rays: World::sense with the noise of apply_sensor_noise, and no scan.
  r.laser.beams = 0;
  auto rays = make_sensor(r);
  CHECK(std::strcmp(rays->kind(), "rays") == 0);
  CHECK(rays->scan_beams() == 0);
  Observation o2;
  rays->sense(w, q, s, o2);
  RayReadings want2 = w.sense(q, r);
  apply_sensor_noise(want2, noise, 7, 3);
  CHECK(o2.scan == nullptr);
  for (int i = 0; i < kNumRays; ++i) CHECK(o2.rays.range[i] == want2.range[i]);
}

TEST_CASE("sensor registry: kinds by name, options checked by their specs, the rule when unnamed") {
  // rays and laser are registered first, in that order, and each kind's factory makes its kind.
  const auto& kinds = sensor_kinds();
  REQUIRE(kinds.size() >= 2);
  CHECK(kinds[0].name == "rays");
  CHECK(kinds[1].name == "laser");
  for (const SensorKind& k : kinds) {
    CHECK(!k.description.empty());
    CHECK(k.name == k.make()->kind());
  }
  RobotConfig r;
  CHECK(std::strcmp(sensor_kind(r), "rays") == 0);  // unnamed: the rule
  r.laser.beams = 10;
  CHECK(std::strcmp(sensor_kind(r), "laser") == 0);
  r.sensor = "rays";  // named: the name wins
  CHECK(std::strcmp(make_sensor(r)->kind(), "rays") == 0);
  r.sensor = "sonar";
  try {
    (void)make_sensor(r);
    FAIL("an unknown kind must throw");
  } catch (const std::invalid_argument& e) {  // names it and the kinds (however many there are)
    CHECK(std::string(e.what()).rfind("sensor: unknown kind 'sonar'; kinds: 'rays' 'laser'", 0) == 0);
  }
  for (const char* kind : {"rays", "laser"}) {
    r.sensor = kind;
    r.sensor_options = {{"colour", 1.0}};
    CHECK_THROWS_WITH_AS(make_sensor(r), (std::string("sensor '") + kind + "': unknown option 'colour' (it takes no options)").c_str(),
                         std::invalid_argument);
  }
}

TEST_CASE("body boxes: hand-computed overlaps (open sets: touching is not overlap)") {
  const BodyBox b{0.0, 0.0, 0.2, 0.1};
  // Unrotated at (1, 1): x in [0.8, 1.2], y in [0.9, 1.1].
  const PlacedBox p = place_box(b, 1.0, 1.0, 0.0, 1.0);
  CHECK(box_overlaps_circle(p, {1.3, 1.0}, 0.11));
  CHECK_FALSE(box_overlaps_circle(p, {1.3, 1.0}, 0.09));
  CHECK(box_overlaps_circle(p, {1.0, 1.0}, 0.01));  // inside
  // Corner (1.2, 1.1): a circle at distance 0.05 * sqrt(2) from it.
  CHECK(box_overlaps_circle(p, {1.25, 1.15}, 0.071));
  CHECK_FALSE(box_overlaps_circle(p, {1.25, 1.15}, 0.070));
  // Rotated by 90 degrees: x in [0.9, 1.1], y in [0.8, 1.2].
  const PlacedBox r = place_box(b, 1.0, 1.0, 1.0, 0.0);
  CHECK(box_overlaps_circle(r, {1.0, 1.28}, 0.09));
  CHECK_FALSE(box_overlaps_circle(r, {1.15, 1.0}, 0.04));
  // A convex square [1.15, 1.5]^2 against the unrotated box: separated on y (1.1 < 1.15).
  const Vec2 sq[4] = {{1.15, 1.15}, {1.5, 1.15}, {1.5, 1.5}, {1.15, 1.5}};
  const Vec2 nq[4] = {{0, -1}, {1, 0}, {0, 1}, {-1, 0}};
  CHECK_FALSE(box_overlaps_convex(p, sq, nq, 4));
  const Vec2 sq2[4] = {{1.15, 1.05}, {1.5, 1.05}, {1.5, 1.5}, {1.15, 1.5}};
  CHECK(box_overlaps_convex(p, sq2, nq, 4));
  // A diamond off the box's corner (1.2, 1.1): the box's axes do not separate them (their
  // projections overlap on x and y), one of the diamond's edge normals does.
  const Vec2 dm[4] = {{1.28, 1.08}, {1.38, 1.18}, {1.28, 1.28}, {1.18, 1.18}};
  const double h = std::sqrt(0.5);
  const Vec2 nd[4] = {{h, -h}, {h, h}, {-h, h}, {-h, -h}};
  CHECK_FALSE(box_overlaps_convex(p, dm, nd, 4));
  const Vec2 dm2[4] = {{1.23, 1.03}, {1.33, 1.13}, {1.23, 1.23}, {1.13, 1.13}};  // x + y = 2.26 < 2.3
  CHECK(box_overlaps_convex(p, dm2, nd, 4));
  CHECK(box_leaves(place_box(b, 0.15, 1.0, 0.0, 1.0), 6, 6));
  CHECK_FALSE(box_leaves(place_box(b, 0.25, 1.0, 0.0, 1.0), 6, 6));
}

TEST_CASE("footprints: the Jackal's envelope and names; presets by name") {
  const Footprint j = jackal_footprint();
  CHECK(j.count == 5);
  CHECK(j.circumradius() == doctest::Approx(std::hypot(0.229, 0.2078)));
  CHECK(std::strcmp(footprint_name(j), "jackal") == 0);
  CHECK(std::strcmp(footprint_name(Footprint{}), "disc") == 0);
  CHECK_THROWS_AS(footprint_named("box"), std::invalid_argument);
  CHECK(robot_preset("paper").options.robot.radius == RobotConfig{}.radius);
  CHECK_THROWS_WITH_AS(robot_preset("husky"), doctest::Contains("robot: expected one of paper, jackal"),
                       std::invalid_argument);
  const EpisodeOptions& c = robot_preset("jackal_challenge").options;
  CHECK(c.robot.laser.beams == 720);
  CHECK(c.robot.drive.reverse);
  CHECK_NOTHROW(validate_options(c));
}

TEST_CASE("the challenge's Jackal: boxes, drive and laser allocate nothing per step") {
  const Map m = metre_map();
  World w(m);
  EpisodeOptions o = robot_preset("jackal_challenge").options;
  o.max_steps = 200;
  test::Constant c(0.6, 0.3);
  EpisodeStepper st;
  st.reset(w, o);
  c.reset(st.context());
  st.step(c.command(st.observe()));  // the first scan builds the circle order of its cell
  st.step(c.command(st.observe()));
  g_allocations = 0;
  g_counting = true;
  int n = 0;
  while (!st.done() && n < 60) {
    st.step(c.command(st.observe()));
    ++n;
  }
  g_counting = false;
  CHECK(n > 10);
  CHECK(g_allocations.load() == 0);
}

TEST_CASE("every native controller kind allocates nothing per step, on the laser and on the rays") {
  const Map m = metre_map();
  REQUIRE(!controller_kinds().empty());
  for (const ControllerKind& kind : controller_kinds()) {
    for (const char* robot : {"jackal_challenge", "paper_rays"}) {
      CAPTURE(kind.name);
      CAPTURE(robot);
      World w(m);
      EpisodeOptions o = robot_preset("jackal_challenge").options;
      if (std::strcmp(robot, "paper_rays") == 0) o.robot.laser.beams = 0;  // the three readings
      o.max_steps = 200;
      const std::unique_ptr<Controller> c = make_controller(kind.name);
      EpisodeStepper st;
      st.reset(w, o);
      c->reset(st.context());
      st.step(c->command(st.observe()));  // the first scan builds the circle order of its cell
      st.step(c->command(st.observe()));
      g_allocations = 0;
      g_counting = true;
      int n = 0;
      while (!st.done() && n < 60) {
        st.step(c->command(st.observe()));
        ++n;
      }
      g_counting = false;
      CHECK(n > 10);
      CHECK(g_allocations.load() == 0);
    }
  }
}

TEST_CASE("the controller registry names an unknown kind and a bad option") {
  CHECK_THROWS_WITH_AS(make_controller("mpc"), doctest::Contains("controller 'mpc': not a native controller kind (kinds: "),
                       std::invalid_argument);
  for (const ControllerKind& kind : controller_kinds()) {
    CAPTURE(kind.name);
    CHECK(make_controller(kind.name)->name() == kind.name);
    const std::string message = "controller '" + kind.name + "': unknown option 'nope'";
    CHECK_THROWS_WITH_AS(make_controller(kind.name, {{"nope", 1.0}}), doctest::Contains(message.c_str()),
                         std::invalid_argument);
  }
}
