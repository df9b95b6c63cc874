// iaofc._core.sim: the navigation simulator for Python. Converts arguments (points as
// [x, y] pairs, traces as numpy arrays) and releases the GIL around episodes; the logic
// lives in cpp/iaofc/sim and python/iaofc/sim.
#include <nanobind/stl/unique_ptr.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "common.hpp"
#include "iaofc/fuzzy/fuzzy_system.hpp"
#include "iaofc/sim/apf.hpp"
#include "iaofc/sim/batch.hpp"
#include "iaofc/sim/dwa.hpp"
#include "iaofc/sim/episode.hpp"
#include "iaofc/sim/free_space.hpp"
#include "iaofc/sim/fuzzy_controller.hpp"
#include "iaofc/sim/geometry.hpp"
#include "iaofc/sim/map.hpp"
#include "iaofc/sim/random_map.hpp"
#include "iaofc/sim/vector_env.hpp"
#include "iaofc/sim/world.hpp"

namespace iaofc::bind {
namespace {
using namespace iaofc::sim;
using namespace nb::literals;
using Pt = std::array<double, 2>;
using Pts = std::vector<Pt>;

Polygon to_polygon(const Pts& p) {
  Polygon out;
  out.reserve(p.size());
  for (const Pt& q : p) out.push_back({q[0], q[1]});
  return out;
}
Pts from_polygon(const Polygon& p) {
  Pts out;
  out.reserve(p.size());
  for (const Vec2& q : p) out.push_back({q.x, q.y});
  return out;
}
Pt pt(Vec2 v) { return {v.x, v.y}; }

const char* kind_name(ShapeKind k) {
  return k == ShapeKind::Polygon ? "polygon" : k == ShapeKind::Circle ? "circle" : "rect";
}
const char* mode_name(MotionMode m) {
  switch (m) {
    case MotionMode::Velocity: return "velocity";
    case MotionMode::Once: return "once";
    case MotionMode::Bounce: return "bounce";
    case MotionMode::Loop: return "loop";
    case MotionMode::Keyframes: return "keyframes";
  }
  return "?";
}
MotionMode mode_of(const std::string& s) {
  if (s == "once") return MotionMode::Once;
  if (s == "bounce") return MotionMode::Bounce;
  if (s == "loop") return MotionMode::Loop;
  throw std::invalid_argument("mode: must be 'once', 'bounce' or 'loop', got '" + s + "'");
}

// A copy of a vector as a 1-D (or 2-D: rows x cols) numpy array owned by Python.
nb::ndarray<nb::numpy, double> to_numpy(const std::vector<double>& v, std::size_t rows = 0,
                                        std::size_t cols = 0, bool matrix = false) {
  auto* data = new std::vector<double>(v);
  nb::capsule owner(data, [](void* p) noexcept { delete static_cast<std::vector<double>*>(p); });
  if (!matrix) {
    const std::size_t shape[1] = {data->size()};
    return nb::ndarray<nb::numpy, double>(data->data(), 1, shape, owner);
  }
  const std::size_t shape[2] = {rows, cols};
  return nb::ndarray<nb::numpy, double>(data->data(), 2, shape, owner);
}

nb::dict trace_dict(const Trace& t) {
  nb::dict d;
  d["x"] = to_numpy(t.x);
  d["y"] = to_numpy(t.y);
  d["theta"] = to_numpy(t.theta);
  d["time"] = to_numpy(t.time);
  d["v"] = to_numpy(t.v);
  d["omega"] = to_numpy(t.omega);
  d["Steer"] = to_numpy(t.steer);
  d["DistanceFront"] = to_numpy(t.distance_front);
  d["DistanceFrontLeft"] = to_numpy(t.distance_front_left);
  d["DistanceFrontRight"] = to_numpy(t.distance_front_right);
  d["AngleGoal"] = to_numpy(t.angle_goal);
  d["Turn"] = to_numpy(t.turn);
  d["DistanceGoal"] = to_numpy(t.distance_goal);
  d["clearance"] = to_numpy(t.clearance);
  // (steps + 1) x num_dynamic, also when there is no moving obstacle.
  const std::size_t rows = t.x.size(), nd = t.num_dynamic;
  d["dynamic_x"] = to_numpy(t.dynamic_x, rows, nd, true);
  d["dynamic_y"] = to_numpy(t.dynamic_y, rows, nd, true);
  d["dynamic_angle"] = to_numpy(t.dynamic_angle, rows, nd, true);
  if (!t.lookahead_x.empty()) {
    d["lookahead_x"] = to_numpy(t.lookahead_x);
    d["lookahead_y"] = to_numpy(t.lookahead_y);
  }
  if (t.scan_beams) d["scan"] = to_numpy(t.scan, t.scan.size() / t.scan_beams, t.scan_beams, true);
  return d;
}

template <typename T> using Arr1 = nb::ndarray<T, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
template <typename T> using Arr2 = nb::ndarray<T, nb::ndim<2>, nb::c_contig, nb::device::cpu>;

template <typename A>
void need_shape(const A& a, const char* name, std::size_t rows, std::size_t cols = 0) {
  const bool ok = a.shape(0) == rows && (a.ndim() == 1 || a.shape(1) == cols);
  if (!ok)
    throw std::invalid_argument(std::string(name) + ": expected shape (" + std::to_string(rows) +
                                (a.ndim() == 2 ? ", " + std::to_string(cols) : std::string()) + ")");
}
}  // namespace

void init_sim(nb::module_ m) {
  nb::class_<Shape>(m, "Shape", "An obstacle shape (polygon, circle or rect), map units.")
      .def_static("polygon", [](const Pts& p) { return Shape::polygon(to_polygon(p)); }, "points"_a)
      .def_static("circle", [](Pt c, double r) { return Shape::circle({c[0], c[1]}, r); }, "center"_a, "radius"_a)
      .def_static("rect", [](Pt c, Pt size, double angle) { return Shape::rect({c[0], c[1]}, size[0], size[1], angle); },
                  "center"_a, "size"_a, "angle"_a = 0.0)
      .def_prop_ro("kind", [](const Shape& s) { return std::string(kind_name(s.kind)); })
      .def_prop_ro("points", [](const Shape& s) { return from_polygon(s.points); })
      .def_prop_ro("center", [](const Shape& s) { return pt(s.center); })
      .def_prop_ro("radius", [](const Shape& s) { return s.radius; })
      .def_prop_ro("size", [](const Shape& s) { return pt(s.size); })
      .def_prop_ro("angle", [](const Shape& s) { return s.angle_deg; })
      .def("outline", [](const Shape& s) { return from_polygon(s.outline()); })
      .def("convex_pieces", [](const Shape& s) {
        std::vector<Pts> out;
        if (s.kind == ShapeKind::Polygon)
          for (const Polygon& p : convex_decomposition(s.points)) out.push_back(from_polygon(p));
        else if (s.kind == ShapeKind::Rect) out.push_back(from_polygon(s.outline()));
        return out;
      });

  nb::class_<DynamicObstacle>(m, "DynamicObstacle", "A moving obstacle.")
      .def_prop_ro("shape", [](const DynamicObstacle& d) { return d.shape; })
      .def_prop_ro("mode", [](const DynamicObstacle& d) { return std::string(mode_name(d.mode)); })
      .def_prop_ro("velocity", [](const DynamicObstacle& d) { return pt(d.velocity); })
      .def_prop_ro("waypoints", [](const DynamicObstacle& d) { return from_polygon(d.waypoints); })
      .def_prop_ro("speed", [](const DynamicObstacle& d) { return d.speed; })
      .def_prop_ro("keyframes",
                   [](const DynamicObstacle& d) {
                     std::vector<std::array<double, 3>> k;
                     for (const Keyframe& f : d.keyframes) k.push_back({f.t, f.p.x, f.p.y});
                     return k;
                   })
      .def_prop_ro("duration", [](const DynamicObstacle& d) { return d.duration; })
      .def("displacement", [](const DynamicObstacle& d, double t) { return pt(d.displacement(t)); }, "t"_a)
      .def(
          "positions",
          [](const DynamicObstacle& d, nb::ndarray<const double, nb::ndim<1>, nb::c_contig, nb::device::cpu> t) {
            const Motion motion(d);
            const Vec2 ref = d.shape.reference_point();
            const std::size_t n = t.shape(0);
            auto* out = new std::vector<double>(2 * n);
            {
              nb::gil_scoped_release release;
              for (std::size_t k = 0; k < n; ++k) {
                const Vec2 p = ref + motion.displacement(t.data()[k]);
                (*out)[2 * k] = p.x;
                (*out)[2 * k + 1] = p.y;
              }
            }
            nb::capsule owner(out, [](void* p) noexcept { delete static_cast<std::vector<double>*>(p); });
            return nb::ndarray<nb::numpy, double, nb::ndim<2>>(out->data(), {n, 2}, owner);
          },
          "t"_a, "The reference point's positions at the world times t (s), one row each.");

  nb::class_<Map>(m, "Map", "A navigation map (native). Build with add_*; validate() names the JSON path.")
      .def("__init__",
           [](Map* self, const std::string& name, Pt size, Pt start, std::optional<double> heading, Pt goal) {
             new (self) Map();
             self->name = name;
             self->width = size[0];
             self->height = size[1];
             self->start = {start[0], start[1]};
             self->start_heading_deg = heading;
             self->goal = {goal[0], goal[1]};
           },
           "name"_a, "size"_a, "start"_a, "heading"_a.none(), "goal"_a)
      .def("add_obstacle", [](Map& mp, const Shape& s) { mp.obstacles.push_back(s); }, "shape"_a)
      .def("add_moving",
           [](Map& mp, const Shape& s, Pt v) {
             DynamicObstacle d;
             d.shape = s;
             d.mode = MotionMode::Velocity;
             d.velocity = {v[0], v[1]};
             mp.dynamic.push_back(d);
           },
           "shape"_a, "velocity"_a)
      .def("add_path_follower",
           [](Map& mp, const Shape& s, const Pts& waypoints, double speed, const std::string& mode) {
             DynamicObstacle d;
             d.shape = s;
             d.mode = mode_of(mode);
             d.waypoints = to_polygon(waypoints);
             d.speed = speed;
             mp.dynamic.push_back(d);
           },
           "shape"_a, "waypoints"_a, "speed"_a, "mode"_a)
      .def("add_keyframed",
           [](Map& mp, const Shape& s, const std::vector<std::array<double, 3>>& keys, double duration) {
             DynamicObstacle d;
             d.shape = s;
             d.mode = MotionMode::Keyframes;
             for (const auto& k : keys) d.keyframes.push_back({k[0], {k[1], k[2]}});
             d.duration = duration;
             mp.dynamic.push_back(d);
           },
           "shape"_a, "keyframes"_a, "duration"_a)
      .def("validate", [](const Map& mp) { validate_map(mp); })
      .def_prop_ro("name", [](const Map& mp) { return mp.name; })
      .def_prop_ro("size", [](const Map& mp) { return Pt{mp.width, mp.height}; })
      .def_prop_ro("start", [](const Map& mp) { return pt(mp.start); })
      .def_prop_ro("heading", [](const Map& mp) { return mp.start_heading_deg; })
      .def_prop_ro("start_heading", &Map::start_heading)
      .def_prop_ro("goal", [](const Map& mp) { return pt(mp.goal); })
      .def_prop_ro("obstacles", [](const Map& mp) { return mp.obstacles; })
      .def_prop_ro("dynamic", [](const Map& mp) { return mp.dynamic; })
      .def_rw("start_goal_clearance", &Map::start_goal_clearance)
      .def_rw("optimal_time", &Map::optimal_time);

  nb::class_<RandomMapOptions>(m, "RandomMapOptions")
      .def(nb::init<>())
      .def_prop_rw("size", [](const RandomMapOptions& o) { return Pt{o.width, o.height}; },
                   [](RandomMapOptions& o, Pt s) { o.width = s[0]; o.height = s[1]; })
      .def_prop_rw("start", [](const RandomMapOptions& o) { return pt(o.start); },
                   [](RandomMapOptions& o, Pt s) { o.start = {s[0], s[1]}; })
      .def_prop_rw("goal", [](const RandomMapOptions& o) { return pt(o.goal); },
                   [](RandomMapOptions& o, Pt s) { o.goal = {s[0], s[1]}; })
      .def_rw("num_obstacles", &RandomMapOptions::num_obstacles)
      .def_rw("min_size", &RandomMapOptions::min_size)
      .def_rw("max_size", &RandomMapOptions::max_size)
      .def_rw("concave_fraction", &RandomMapOptions::concave_fraction)
      .def_rw("num_dynamic", &RandomMapOptions::num_dynamic)
      .def_rw("dynamic_speed", &RandomMapOptions::dynamic_speed)
      .def_rw("free_radius", &RandomMapOptions::free_radius)
      .def_rw("ensure_path", &RandomMapOptions::ensure_path)
      .def_rw("path_clearance", &RandomMapOptions::path_clearance)
      .def_rw("path_resolution", &RandomMapOptions::path_resolution);
  m.def("random_map", [](std::uint64_t seed, RandomMapOptions o) { return random_map(seed, o); },  // o: a copy
        "seed"_a, "options"_a, nb::call_guard<nb::gil_scoped_release>());

  m.attr("DEFAULT_PATH_CLEARANCE") = kDefaultPathClearance;
  m.attr("DEFAULT_START_GOAL_CLEARANCE") = kStartGoalClearance;
  m.attr("DEFAULT_PATH_RESOLUTION") = kDefaultPathResolution;
  m.def("free_space_path",
        [](const Map& shared_map, double clearance, double resolution, bool want_path) {
          const Map mp = shared_map;  // a copy under the GIL, as in run_episode
          FreeSpacePath r;
          {
            nb::gil_scoped_release release;
            if (want_path) r = free_space_path(mp, clearance, resolution);
            else r.exists = path_exists(mp, clearance, resolution);
          }
          return std::make_pair(r.exists, from_polygon(r.points));
        },
        "map"_a, "clearance"_a, "resolution"_a, "path"_a = true,
        "(exists, polyline) of the static free-space check (GIL released); the polyline is empty "
        "without a path or with path=False.");

  m.def("polygon_problem", [](const Pts& p) { return polygon_problem(to_polygon(p)); }, "points"_a);
  m.def("convex_decomposition",
        [](const Pts& p, int max_vertices) {
          std::vector<Pts> out;
          for (const Polygon& q : convex_decomposition(to_polygon(p), max_vertices)) out.push_back(from_polygon(q));
          return out;
        },
        "points"_a, "max_vertices"_a = kMaxPieceVertices);

  nb::class_<World>(m, "World", "A map built into Box2D (reusable: reset() before each episode).")
      .def(nb::init<const Map&, double>(), "map"_a, "scale"_a = 0.0,
           "scale: Box2D units per map unit; 0 = default_world_scale (0.1 for the 500 x 500 maps)")
      .def_prop_ro("scale", &World::scale)
      .def("set_time", &World::set_time, "t"_a)
      .def("reset", &World::reset)
      .def_prop_ro("time", &World::time)
      .def("guidance_path",
           [](const World& w, double clearance, double resolution, double inflation, double inflation_weight) {
             Pts pts;
             {
               nb::gil_scoped_release release;
               pts = from_polygon(w.guidance_path(clearance, resolution, inflation, inflation_weight).points);
             }
             return pts;
           },
           "clearance"_a, "resolution"_a, "inflation"_a = 0.0, "inflation_weight"_a = 0.0,
           "The smoothed shortest path (planned once per clearance, resolution, inflation, weight).")
      .def("cast_ray", [](const World& w, Pt from, double angle, double range) {
             const RayHit h = w.cast_ray({from[0], from[1]}, angle, range);
             return std::make_pair(h.distance, h.obstacle);
           }, "origin"_a, "angle"_a, "range"_a)
      .def("sense", [](const World& w, std::array<double, 3> q, const RobotConfig& r) {
             const RayReadings rr = w.sense({q[0], q[1], q[2]}, r);
             return std::make_pair(rr.range, rr.obstacle);
           }, "pose"_a, "robot"_a)
      .def("disc_collides", [](const World& w, Pt c, double r) { return w.disc_collides({c[0], c[1]}, r); },
           "center"_a, "radius"_a)
      .def("clearance", [](const World& w, Pt c, double r) { return w.clearance({c[0], c[1]}, r); },
           "center"_a, "radius"_a)
      .def("scan",
           [](const World& w, std::array<double, 3> q, const RobotConfig& r) {
             LaserScan s;
             std::vector<double> obstacle;
             {
               nb::gil_scoped_release release;
               const LaserScanner scanner(r);
               scanner.scan(w.laser_scene(), w, {q[0], q[1], q[2]}, s);
               obstacle.assign(s.obstacle.begin(), s.obstacle.end());
             }
             return std::make_pair(to_numpy(s.range), to_numpy(obstacle));
           },
           "pose"_a, "robot"_a,
           "The noiseless laser scan of robot.laser from pose (x, y, theta): (ranges from the sensor, "
           "obstacle ids as floats; -1 = miss).")
      .def("dynamic_pose", [](const World& w, std::size_t j) {
             const Pose p = w.dynamic_pose(j);
             return std::array<double, 3>{p.x, p.y, p.theta};
           }, "index"_a);

  nb::class_<RobotConfig>(m, "RobotConfig")
      .def(nb::init<>())
      .def_rw("radius", &RobotConfig::radius)
      .def_rw("v_max", &RobotConfig::v_max)
      .def_rw("omega_max", &RobotConfig::omega_max)
      .def_rw("dt", &RobotConfig::dt)
      .def_rw("ray_range", &RobotConfig::ray_range)
      .def_rw("ray_angle_deg", &RobotConfig::ray_angle_deg)
      .def_rw("v_accel", &RobotConfig::v_accel)
      .def_rw("omega_accel", &RobotConfig::omega_accel)
      .def_rw("slow_distance", &RobotConfig::slow_distance)
      .def_rw("min_fraction", &RobotConfig::min_fraction)
      .def_rw("laser", &RobotConfig::laser);
  nb::class_<LaserConfig>(m, "LaserConfig")
      .def(nb::init<>())
      .def_rw("beams", &LaserConfig::beams)
      .def_rw("fov_deg", &LaserConfig::fov_deg)
      .def_rw("range", &LaserConfig::range)
      .def_rw("offset", &LaserConfig::offset)
      .def_rw("sector_deg", &LaserConfig::sector_deg);
  m.def("time_scans",
        [](const World& w, const RobotConfig& r, const std::vector<std::array<double, 3>>& poses, int repeats,
           bool box2d) {
          std::vector<Pose> ps;
          for (const auto& q : poses) ps.push_back({q[0], q[1], q[2]});
          nb::gil_scoped_release release;
          return box2d ? time_box2d_scans(w, r, ps, repeats) : time_scans(w, r, ps, repeats);
        },
        "world"_a, "robot"_a, "poses"_a, "repeats"_a, "box2d"_a = false,
        "Benchmark: seconds per scan of robot.laser over the poses (box2d=True: the same beams as "
        "World.cast_ray calls), best of `repeats` passes (GIL released).");
  m.def("laser_kernels", &laser_kernels,
        "The scan's beam kernels in use: 'avx2' or 'baseline' (the same results).");
  m.def("force_baseline_laser_kernels", &force_baseline_laser_kernels, "on"_a,
        "Tests and benchmarks: run later scans on the baseline kernels (process wide).");
  nb::class_<SensorNoise>(m, "SensorNoise")
      .def(nb::init<>())
      .def_rw("sigma", &SensorNoise::sigma)
      .def_rw("dropout", &SensorNoise::dropout);
  nb::class_<EpisodeOptions>(m, "EpisodeOptions")
      .def(nb::init<>())
      .def_rw("robot", &EpisodeOptions::robot)
      .def_rw("noise", &EpisodeOptions::noise)
      .def_rw("goal_tolerance", &EpisodeOptions::goal_tolerance)
      .def_rw("max_steps", &EpisodeOptions::max_steps)
      .def_rw("seed", &EpisodeOptions::seed)
      .def_rw("clearance", &EpisodeOptions::clearance)
      .def_rw("substep_fraction", &EpisodeOptions::substep_fraction)
      .def_rw("phase", &EpisodeOptions::phase)
      .def_rw("trace_scan", &EpisodeOptions::trace_scan)
      .def_prop_rw("guidance", [](const EpisodeOptions& o) { return std::string(o.guidance.mode == GuidanceMode::Path ? "path" : "goal"); },
                   [](EpisodeOptions& o, const std::string& g) {
                     if (g != "goal" && g != "path")
                       throw std::invalid_argument("guidance: expected 'goal' or 'path', got '" + g + "'");
                     o.guidance.mode = g == "path" ? GuidanceMode::Path : GuidanceMode::Goal;
                   })
      .def_prop_rw("lookahead", [](const EpisodeOptions& o) { return o.guidance.lookahead; },
                   [](EpisodeOptions& o, double v) { o.guidance.lookahead = v; })
      .def_prop_rw("path_margin", [](const EpisodeOptions& o) { return o.guidance.margin; },
                   [](EpisodeOptions& o, double v) { o.guidance.margin = v; })
      .def_prop_rw("path_resolution", [](const EpisodeOptions& o) { return o.guidance.resolution; },
                   [](EpisodeOptions& o, double v) { o.guidance.resolution = v; })
      .def_prop_rw("path_inflation", [](const EpisodeOptions& o) { return o.guidance.inflation; },
                   [](EpisodeOptions& o, double v) { o.guidance.inflation = v; })
      .def_prop_rw("path_inflation_weight", [](const EpisodeOptions& o) { return o.guidance.inflation_weight; },
                   [](EpisodeOptions& o, double v) { o.guidance.inflation_weight = v; })
      .def_prop_rw("cost", [](const EpisodeOptions& o) { return std::string(o.cost == CostMode::Barn ? "barn" : "paper"); },
                   [](EpisodeOptions& o, const std::string& c) {
                     if (c != "paper" && c != "barn")
                       throw std::invalid_argument("cost: expected 'paper' or 'barn', got '" + c + "'");
                     o.cost = c == "barn" ? CostMode::Barn : CostMode::Paper;
                   })
      .def("validate", [](const EpisodeOptions& o) { validate_options(o); });

  nb::class_<EpisodeResult>(m, "EpisodeResult")
      .def_prop_ro("outcome", [](const EpisodeResult& r) { return std::string(outcome_name(r.outcome)); })
      .def_ro("steps", &EpisodeResult::steps)
      .def_ro("time", &EpisodeResult::time)
      .def_ro("path_length", &EpisodeResult::path_length)
      .def_ro("min_clearance", &EpisodeResult::min_clearance)
      .def_ro("mean_clearance", &EpisodeResult::mean_clearance)
      .def_ro("heading_smoothness", &EpisodeResult::heading_smoothness)
      .def_ro("omega_smoothness", &EpisodeResult::omega_smoothness)
      .def_ro("compute_time_per_step", &EpisodeResult::compute_time_per_step)
      .def_ro("final_distance", &EpisodeResult::final_distance)
      .def_ro("cost", &EpisodeResult::cost)
      .def_ro("phase", &EpisodeResult::phase)
      .def_prop_ro("final_pose", [](const EpisodeResult& r) {
        return std::array<double, 3>{r.final_pose.x, r.final_pose.y, r.final_pose.theta};
      });

  nb::class_<Controller>(m, "Controller", "Native controller interface.")
      .def_prop_ro("name", &Controller::name);
  nb::class_<SpeedLaw>(m, "SpeedLaw", "The fuzzy controller's speed: v_max * clamp(min reading / "
                                       "slow_distance, min_fraction, 1).")
      .def(nb::init<>())
      .def_rw("slow_distance", &SpeedLaw::slow_distance)
      .def_rw("min_fraction", &SpeedLaw::min_fraction);
  nb::class_<FuzzyController, Controller>(m, "FuzzyController")
      .def("__init__",
           [](FuzzyController* self, const fuzzy::FuzzySystem& sys, double slow, double min_fraction) {
             new (self) FuzzyController(sys, SpeedLaw{slow, min_fraction});
           },
           "system"_a, "slow_distance"_a = 0.5, "min_fraction"_a = 0.2)
      .def_prop_ro("system", [](const FuzzyController& c) { return c.system(); });

  nb::class_<DWAParams>(m, "DWAParams")
      .def(nb::init<>())
      .def_rw("v_accel", &DWAParams::v_accel)
      .def_rw("omega_accel", &DWAParams::omega_accel)
      .def_rw("horizon", &DWAParams::horizon)
      .def_rw("v_samples", &DWAParams::v_samples)
      .def_rw("omega_samples", &DWAParams::omega_samples)
      .def_rw("heading_weight", &DWAParams::heading_weight)
      .def_rw("clearance_weight", &DWAParams::clearance_weight)
      .def_rw("velocity_weight", &DWAParams::velocity_weight)
      .def_rw("clearance_cap", &DWAParams::clearance_cap)
      .def_rw("safety_margin", &DWAParams::safety_margin)
      .def_rw("memory_steps", &DWAParams::memory_steps);
  nb::class_<DWA, Controller>(m, "DWA").def(nb::init<DWAParams>(), "params"_a);

  nb::class_<APFParams>(m, "APFParams")
      .def(nb::init<>())
      .def_rw("attractive_gain", &APFParams::attractive_gain)
      .def_rw("repulsive_gain", &APFParams::repulsive_gain)
      .def_rw("influence", &APFParams::influence)
      .def_rw("heading_gain", &APFParams::heading_gain)
      .def_rw("tangential", &APFParams::tangential)
      .def_rw("memory_steps", &APFParams::memory_steps);
  nb::class_<APF, Controller>(m, "APF").def(nb::init<APFParams>(), "params"_a);

  m.def("run_episode",
        [](const Map& shared_map, const Controller& controller, const EpisodeOptions& shared_o, bool want_trace) {
          // Copies taken under the GIL: another thread may change the Python objects meanwhile.
          const Map map = shared_map;
          const EpisodeOptions o = shared_o;
          Trace trace;
          EpisodeResult r;
          {
            nb::gil_scoped_release release;
            World world(map);
            // A clone per call: the caller's controller is never changed, so one object can
            // drive episodes in several Python threads at once (docs/threads.md).
            const std::unique_ptr<Controller> mine = controller.clone();
            r = run_episode(world, *mine, o, want_trace ? &trace : nullptr, signal_check());
          }
          nb::object t = want_trace ? nb::object(trace_dict(trace)) : nb::none();
          return std::make_pair(r, t);
        },
        "map"_a, "controller"_a, "options"_a, "trace"_a = false,
        "One episode from the map's start (GIL released). Returns (EpisodeResult, trace dict or None).");

  m.def("run_batch",
        [](const std::vector<Map>& maps, const nb::list& ctrl_list, const std::vector<std::uint64_t>& seeds,
           EpisodeOptions o, int threads, bool want_traces) {  // maps and o are copies
          std::vector<const Controller*> ctrls;
          for (std::size_t k = 0; k < ctrl_list.size(); ++k) {
            Controller* c = nullptr;
            if (!nb::try_cast(ctrl_list[k], c) || !c)
              throw nb::type_error(("controllers[" + std::to_string(k) + "]: not a native Controller").c_str());
            ctrls.push_back(c);
          }
          std::vector<Trace> traces;
          std::vector<EpisodeResult> res;
          {
            nb::gil_scoped_release release;
            res = run_batch(maps, ctrls, batch_jobs(ctrls.size(), maps.size(), seeds), o, threads,
                            want_traces ? &traces : nullptr);
          }
          nb::list tl;
          for (const Trace& t : traces) tl.append(trace_dict(t));
          return std::make_pair(res, tl);
        },
        "maps"_a, "controllers"_a, "seeds"_a, "options"_a, "threads"_a = 0, "traces"_a = false,
        "Every (controller, map, seed) episode in parallel (GIL released), controller-major order.");

  m.def("run_jobs",
        [](const std::vector<Map>& maps, const nb::list& ctrl_list,
           const std::vector<std::tuple<int, int, std::uint64_t>>& job_list, EpisodeOptions o, int threads,
           bool want_traces) {  // maps and o are copies
          std::vector<const Controller*> ctrls;
          for (std::size_t k = 0; k < ctrl_list.size(); ++k) {
            Controller* c = nullptr;
            if (!nb::try_cast(ctrl_list[k], c) || !c)
              throw nb::type_error(("controllers[" + std::to_string(k) + "]: not a native Controller").c_str());
            ctrls.push_back(c);
          }
          std::vector<BatchJob> jobs;
          jobs.reserve(job_list.size());
          for (const auto& [c, mp, seed] : job_list) jobs.push_back({c, mp, seed});
          std::vector<Trace> traces;
          std::vector<EpisodeResult> res;
          {
            nb::gil_scoped_release release;
            res = run_batch(maps, ctrls, jobs, o, threads, want_traces ? &traces : nullptr);
          }
          nb::list tl;
          for (const Trace& t : traces) tl.append(trace_dict(t));
          return std::make_pair(res, tl);
        },
        "maps"_a, "controllers"_a, "jobs"_a, "options"_a, "threads"_a = 0, "traces"_a = false,
        "Explicit (controller index, map index, seed) jobs in parallel (GIL released).");

  nb::class_<RewardWeights>(m, "RewardWeights", "Weights of the default step reward (docs/gym.md).")
      .def(nb::init<>())
      .def_rw("progress", &RewardWeights::progress)
      .def_rw("collision", &RewardWeights::collision)
      .def_rw("time", &RewardWeights::time)
      .def_rw("goal", &RewardWeights::goal)
      .def("validate", [](const RewardWeights& w) { validate_reward(w); });

  m.attr("VECTOR_OBS_DIM") = kObsDim;
  m.attr("VECTOR_NUM_METRICS") = static_cast<int>(kNumMetrics);
  m.def("next_episode_seed", &next_episode_seed, "seed"_a, "episode"_a);
  m.def("draw_map", &draw_map, "episode_seed"_a, "num_maps"_a);
  nb::class_<VectorEnv>(m, "VectorEnv",
                        "N navigation episodes stepped together (cpp/iaofc/sim/vector_env.hpp). "
                        "reset/step write into caller-owned numpy arrays with the GIL released.")
      .def("__init__",
           [](VectorEnv* self, std::vector<Map> maps, const EpisodeOptions& o, const RewardWeights& w, int num_envs,
              bool autoreset, int threads, bool include_scan) {
             nb::gil_scoped_release release;
             new (self) VectorEnv(std::move(maps), o, w, num_envs,
                                  autoreset ? AutoReset::NextStep : AutoReset::Disabled, threads, include_scan);
           },
           "maps"_a, "options"_a, "reward"_a, "num_envs"_a, "autoreset"_a, "threads"_a = 0, "include_scan"_a = false)
      .def_prop_ro("obs_dim", &VectorEnv::obs_dim)
      .def_prop_ro("num_envs", &VectorEnv::num_envs)
      .def_prop_ro("num_maps", &VectorEnv::num_maps)
      .def_prop_ro("threads", &VectorEnv::threads)
      .def("reset",
           [](VectorEnv& env, Arr1<const std::int64_t> ids, std::optional<Arr1<const std::uint64_t>> seeds,
              std::optional<Arr1<const std::int64_t>> maps, Arr2<float> obs) {
             const std::size_t n = ids.shape(0), N = static_cast<std::size_t>(env.num_envs());
             if (seeds) need_shape(*seeds, "seeds", n);
             if (maps) need_shape(*maps, "maps", n);
             need_shape(obs, "obs", N, static_cast<std::size_t>(env.obs_dim()));
             nb::gil_scoped_release release;
             env.reset(ids.data(), n, seeds ? seeds->data() : nullptr, maps ? maps->data() : nullptr, obs.data());
           },
           "indices"_a, "seeds"_a.none(), "maps"_a.none(), "obs"_a)
      .def("bind_outputs",
           [](VectorEnv& env, Arr2<float> obs, Arr1<double> reward, Arr1<bool> terminated, Arr1<bool> truncated,
              Arr1<bool> ended, Arr1<bool> reset, Arr2<double> metrics, Arr1<double> distance,
              Arr1<double> prev_distance) {
             const std::size_t N = static_cast<std::size_t>(env.num_envs());
             need_shape(obs, "obs", N, static_cast<std::size_t>(env.obs_dim()));
             need_shape(reward, "reward", N);
             need_shape(terminated, "terminated", N);
             need_shape(truncated, "truncated", N);
             need_shape(ended, "ended", N);
             need_shape(reset, "reset", N);
             need_shape(metrics, "metrics", N, kNumMetrics);
             need_shape(distance, "distance", N);
             need_shape(prev_distance, "prev_distance", N);
             env.bind_outputs(StepOutput{obs.data(), reward.data(), terminated.data(), truncated.data(), ended.data(),
                                         reset.data(), metrics.data(), distance.data(), prev_distance.data()});
           },
           // The arrays live as long as the VectorEnv (step() writes into them).
           nb::keep_alive<1, 2>(), nb::keep_alive<1, 3>(), nb::keep_alive<1, 4>(), nb::keep_alive<1, 5>(),
           nb::keep_alive<1, 6>(), nb::keep_alive<1, 7>(), nb::keep_alive<1, 8>(), nb::keep_alive<1, 9>(),
           nb::keep_alive<1, 10>(),
           "obs"_a, "reward"_a, "terminated"_a, "truncated"_a, "ended"_a, "reset"_a, "metrics"_a, "distance"_a,
           "prev_distance"_a,
           "The arrays every step() writes into (checked once here, so a step converts one array).")
      .def("step",
           [](VectorEnv& env, Arr2<const float> actions) {
             if (!env.outputs_bound()) throw nb::value_error("step: call bind_outputs(...) first");
             need_shape(actions, "actions", static_cast<std::size_t>(env.num_envs()), 2);
             nb::gil_scoped_release release;
             env.step(actions.data());
           },
           "actions"_a, "One step of every environment into the bound arrays (GIL released).")
      .def("done", [](const VectorEnv& e, int i) { return e.done(i); }, "index"_a)
      .def("map_index", [](const VectorEnv& e, int i) { return e.map_index(i); }, "index"_a)
      .def("episode_seed", [](const VectorEnv& e, int i) { return e.episode_seed(i); }, "index"_a)
      .def("pose", [](const VectorEnv& e, int i) {
             const Pose p = e.pose(i);
             return std::array<double, 3>{p.x, p.y, p.theta};
           }, "index"_a)
      .def("result", [](const VectorEnv& e, int i) { return e.result(i); }, "index"_a)
      .def("episodes",
           [](const VectorEnv& e, Arr1<std::int64_t> maps, Arr1<std::uint64_t> seeds) {
             need_shape(maps, "maps", static_cast<std::size_t>(e.num_envs()));
             need_shape(seeds, "seeds", static_cast<std::size_t>(e.num_envs()));
             e.episodes(maps.data(), seeds.data());
           },
           "maps"_a, "seeds"_a, "Writes every environment's map index and episode seed.")
      .def("set_tracing", &VectorEnv::set_tracing, "on"_a)
      .def("trace", [](const VectorEnv& e, int i) -> nb::object {
             const Trace* t = e.trace(i);
             return t ? nb::object(trace_dict(*t)) : nb::none();
           }, "index"_a);
}

}  // namespace iaofc::bind
