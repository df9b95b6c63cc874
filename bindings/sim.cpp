// iaofc._core.sim: the navigation simulator for Python. Converts arguments (points as
// [x, y] pairs, traces as numpy arrays) and releases the GIL around episodes; the logic
// lives in cpp/iaofc/sim and python/iaofc/sim.
#include <nanobind/stl/map.h>
#include <nanobind/stl/unique_ptr.h>
#include <nanobind/stl/variant.h>
#include <nanobind/trampoline.h>

#include <array>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "common.hpp"
#include "iaofc/fuzzy/fuzzy_system.hpp"
#include "iaofc/sim/apf.hpp"
#include "iaofc/sim/costmap.hpp"
#include "iaofc/sim/grid_planner.hpp"
#include "iaofc/sim/batch.hpp"
#include "iaofc/sim/controller_probe.hpp"
#include "iaofc/sim/controller_registry.hpp"
#include "iaofc/sim/dwa.hpp"
#include "iaofc/sim/episode.hpp"
#include "iaofc/sim/free_space.hpp"
#include "iaofc/sim/fuzzy_controller.hpp"
#include "iaofc/sim/geometry.hpp"
#include "iaofc/sim/map.hpp"
#include "iaofc/sim/move_base.hpp"
#include "iaofc/sim/random_map.hpp"
#include "iaofc/sim/robot_presets.hpp"
#include "iaofc/sim/sensor.hpp"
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

// e, once no other thread is stepping or resetting it (RuntimeError otherwise).
const VectorEnv& idle(const VectorEnv& e) {
  e.busy().check_idle("VectorEnv");
  return e;
}

template <typename A>
void need_shape(const A& a, const char* name, std::size_t rows, std::size_t cols = 0) {
  const bool ok = a.shape(0) == rows && (a.ndim() == 1 || a.shape(1) == cols);
  if (!ok)
    throw std::invalid_argument(std::string(name) + ": expected shape (" + std::to_string(rows) +
                                (a.ndim() == 2 ? ", " + std::to_string(cols) : std::string()) + ")");
}

// ---------------------------------------------------------------- controllers written in Python
// A Python subclass of Controller (iaofc.sim.Controller) drives episodes through this
// trampoline like a native controller (docs/sim.md, "A controller in Python"; threads:
// docs/threads.md). Every call into Python takes the GIL (the trampoline's ticket or
// gil_scoped_acquire), so run_batch's OpenMP threads take turns in the Python parts and run the
// native parts at once.

// What command() receives: a copy of the step's Observation that owns its scan (a Python
// controller may keep it after the call); also what probe_controller takes.
using PyObservation = ObservationCopy;

Command to_command(nb::handle r, const std::string& who) {
  Command c;
  if (nb::try_cast(r, c)) return c;
  if (nb::isinstance<nb::sequence>(r) && !nb::isinstance<nb::str>(r)) {
    const nb::sequence seq = nb::borrow<nb::sequence>(r);
    const std::size_t n = nb::len(seq);
    double v = 0.0, w = 0.0;
    if ((n == 2 || n == 3) && nb::try_cast(seq[0], v) && nb::try_cast(seq[1], w)) {
      c.v = v;
      c.omega = w;
      if (n == 3 && !nb::try_cast(seq[2], c.steer)) c.steer = std::nan("");
      return c;
    }
  }
  throw nb::type_error(("controller " + who + ": command() must return a Command or (v, omega), got " +
                        nb::cast<std::string>(nb::repr(r)).substr(0, 80)).c_str());
}

// Owns one Python controller (a clone) for the C++ side; its calls go to the Python object.
class PyControllerRef final : public Controller {
 public:
  PyControllerRef(nb::object obj, Controller* target) : obj_(std::move(obj)), target_(target) {}
  ~PyControllerRef() override {
    nb::gil_scoped_acquire gil;  // destroyed where the GIL is released (a batch's threads)
    obj_.reset();
  }
  void reset(const EpisodeContext& ctx) override { target_->reset(ctx); }
  Command command(const Observation& obs) override { return target_->command(obs); }
  std::unique_ptr<Controller> clone() const override { return target_->clone(); }
  std::string name() const override { return target_->name(); }

 private:
  nb::object obj_;
  Controller* target_;
};

struct PyController : Controller {
  NB_TRAMPOLINE(Controller);
  // Not pure in Python: a controller without state needs no reset().
  void reset(const EpisodeContext& ctx) override {
    nb::detail::ticket t(nb_trampoline, "reset", nb::detail::str_hash("reset"), false);
    if (t.key.is_valid()) nb_trampoline.base().attr(t.key)(ctx);
  }
  Command command(const Observation& obs) override {
    nb::detail::ticket t(nb_trampoline, "command", nb::detail::str_hash("command"), true);
    PyObservation copy{obs, obs.scan ? obs.scan->range : std::vector<double>{}};
    copy.obs.scan = nullptr;
    nb::object r = nb_trampoline.base().attr(t.key)(nb::cast(std::move(copy)));
    return to_command(r, type_name());
  }
  // A Python controller's clone is what its clone() method returns (iaofc.sim.Controller's:
  // a deep copy), a distinct Controller: each episode (each thread of a batch) drives its own.
  std::unique_ptr<Controller> clone() const override {
    nb::gil_scoped_acquire gil;
    const nb::handle self = nb_trampoline.base();
    if (!nb::hasattr(self, "clone"))
      throw nb::type_error(("controller " + type_name() +
                            ": a Python controller needs clone() (iaofc.sim.Controller's deep-copies it)").c_str());
    nb::object c = self.attr("clone")();
    Controller* target = nullptr;
    if (!nb::try_cast(c, target) || !target)
      throw nb::type_error(("controller " + type_name() + ": clone() must return a Controller").c_str());
    if (c.is(self))
      throw nb::value_error(("controller " + type_name() +
                             ": clone() returned the controller itself; each episode needs its own copy").c_str());
    return std::make_unique<PyControllerRef>(std::move(c), target);
  }
  // The Python attribute `name` (iaofc.sim.Controller's: the class name). A subclass of the
  // native class that defines none reaches this again through the base property: its type's name.
  std::string name() const override {
    nb::gil_scoped_acquire gil;
    thread_local bool inside = false;
    if (inside) return type_name();
    inside = true;
    try {
      std::string n = nb::cast<std::string>(nb::str(nb_trampoline.base().attr("name")));
      inside = false;
      return n;
    } catch (...) {
      inside = false;
      throw;
    }
  }

 private:
  std::string type_name() const {
    nb::gil_scoped_acquire gil;
    return nb::cast<std::string>(nb::handle((PyObject*)Py_TYPE(nb_trampoline.base().ptr())).attr("__name__"));
  }
};

void bind_python_controllers(nb::module_& m) {
  nb::class_<Command>(m, "Command", "What a controller returns each step: v (units/s), omega (rad/s, "
                                    "counter-clockwise), steer (the fuzzy controllers' Steer; NaN otherwise).")
      .def(nb::init<>())
      .def("__init__", [](Command* self, double v, double omega, double steer) {
             new (self) Command{v, omega, steer};
           }, "v"_a, "omega"_a, "steer"_a = std::nan(""))
      .def_rw("v", &Command::v)
      .def_rw("omega", &Command::omega)
      .def_rw("steer", &Command::steer);
  nb::class_<EpisodeContext>(m, "EpisodeContext", "What a controller knows at an episode's start.")
      .def_ro("robot", &EpisodeContext::robot)
      .def_prop_ro("start", [](const EpisodeContext& c) { return pt(c.start); })
      .def_prop_ro("goal", [](const EpisodeContext& c) { return pt(c.goal); })
      .def_ro("start_heading", &EpisodeContext::start_heading);
  nb::class_<PyObservation>(m, "Observation", "What a controller sees at a step (a copy it may keep).")
      .def("__init__",
           [](PyObservation* self, std::array<double, 3> pose, Pt goal, double dleft, double dfront, double dright,
              double angle_goal, double distance_goal, double turn, double v, double omega, int step, double time,
              std::optional<std::vector<double>> scan) {
             PyObservation* o = new (self) PyObservation{};
             o->obs.pose = Pose{pose[0], pose[1], pose[2]};
             o->obs.goal = {goal[0], goal[1]};
             const double r[kNumRays] = {dleft, dfront, dright};
             for (int i = 0; i < kNumRays; ++i) {
               o->obs.rays.range[i] = r[i];
               o->obs.rays.obstacle[i] = r[i] < 1.0 ? 0 : kNoObstacle;  // a reading below 1 saw obstacle 0
             }
             o->obs.angle_goal = angle_goal;
             o->obs.distance_goal = distance_goal;
             o->obs.turn = turn;
             o->obs.v = v;
             o->obs.omega = omega;
             o->obs.step = step;
             o->obs.time = time;
             if (scan) o->scan = *scan;
           },
           "pose"_a, "goal"_a, "dleft"_a = 1.0, "dfront"_a = 1.0, "dright"_a = 1.0, "angle_goal"_a = 0.0,
           "distance_goal"_a = 1.0, "turn"_a = 0.0, "v"_a = 0.0, "omega"_a = 0.0, "step"_a = 0, "time"_a = 0.0,
           "scan"_a = nb::none(),
           "A hand-built observation for probe_controller (readings normalised as the sensors' are; scan: "
           "ranges from the sensor, one per beam of the robot's laser).")
      .def_prop_ro("step", [](const PyObservation& o) { return o.obs.step; })
      .def_prop_ro("time", [](const PyObservation& o) { return o.obs.time; })
      .def_prop_ro("pose", [](const PyObservation& o) {
             return std::array<double, 3>{o.obs.pose.x, o.obs.pose.y, o.obs.pose.theta};
           })
      .def_prop_ro("goal", [](const PyObservation& o) { return pt(o.obs.goal); })
      .def_prop_ro("dleft", [](const PyObservation& o) { return o.obs.dleft(); }, "DistanceFrontLeft.")
      .def_prop_ro("dfront", [](const PyObservation& o) { return o.obs.dfront(); }, "DistanceFront.")
      .def_prop_ro("dright", [](const PyObservation& o) { return o.obs.dright(); }, "DistanceFrontRight.")
      .def_prop_ro("angle_goal", [](const PyObservation& o) { return o.obs.angle_goal; })
      .def_prop_ro("distance_goal", [](const PyObservation& o) { return o.obs.distance_goal; })
      .def_prop_ro("turn", [](const PyObservation& o) { return o.obs.turn; })
      .def_prop_ro("v", [](const PyObservation& o) { return o.obs.v; }, "The previous command's v.")
      .def_prop_ro("omega", [](const PyObservation& o) { return o.obs.omega; }, "The previous command's omega.")
      .def_prop_ro("scan", [](const PyObservation& o) -> nb::object {
             if (o.scan.empty()) return nb::none();
             return nb::cast(to_numpy(o.scan));
           }, "The laser's ranges from the sensor (None without the laser).")
      .def("row", [](const PyObservation& o) {
             auto* data = new std::vector<float>(kObsDim);
             observation_row(o.obs, data->data());
             nb::capsule owner(data, [](void* p) noexcept { delete static_cast<std::vector<float>*>(p); });
             const std::size_t shape[2] = {1, static_cast<std::size_t>(kObsDim)};
             return nb::ndarray<nb::numpy, float>(data->data(), 2, shape, owner);
           }, "The observation as the vector env's 1 x 6 float32 row (VECTOR_OBS_NAMES).");
  nb::class_<Controller, PyController>(m, "Controller",
                                       "Controller interface: the native controllers, and Python subclasses "
                                       "(iaofc.sim.Controller) through a trampoline.")
      .def(nb::init<>())
      .def_prop_ro("name", &Controller::name);
  m.def("action_command",
        [](const std::array<float, 2>& a, const RobotConfig& robot) { return action_command(a.data(), robot); },
        "action"_a, "robot"_a,
        "The command a normalised action (a0, a1) asks for (the vector env's scaling, docs/gym.md).");
  m.attr("VECTOR_OBS_NAMES") = nb::cast(std::vector<std::string>(std::begin(kObsNames), std::end(kObsNames)));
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
  m.attr("DEFAULT_REPLAN_HZ") = kDefaultReplanHz;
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
               // A world caches its plans: two threads planning on one world at once would race on
               // the cache, so plans from Python are made one at a time (they are rare and slow).
               static std::mutex planning;
               const std::lock_guard<std::mutex> lock(planning);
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
      .def("body_collides",
           [](const World& w, std::array<double, 3> q, const RobotConfig& r) {
             return w.body_collides({q[0], q[1], q[2]}, r);
           },
           "pose"_a, "robot"_a, "Does robot's body (its footprint) at pose (x, y, theta) overlap an obstacle or leave the map?")
      .def("sweep_collides",
           [](const World& w, std::array<double, 3> q, double v, double omega, const RobotConfig& r,
              double substep_fraction) {
             if (!std::isfinite(q[0]) || !std::isfinite(q[1]) || !std::isfinite(q[2]) || !std::isfinite(v) ||
                 !std::isfinite(omega))
               throw std::invalid_argument("sweep_collides: pose, v and omega must be finite");
             if (!(substep_fraction > 0 && substep_fraction <= 1))
               throw std::invalid_argument("substep_fraction: must be in (0, 1]");
             Pose end;
             const double hit = w.sweep_collides({q[0], q[1], q[2]}, v, omega, r, substep_fraction, &end);
             return std::make_pair(hit, std::array<double, 3>{end.x, end.y, end.theta});
           },
           "pose"_a, "v"_a, "omega"_a, "robot"_a, "substep_fraction"_a = 0.25,
           "The collision sweep of one control period (robot.dt) from pose with (v, omega) at the current time: "
           "(fraction of dt of the first colliding sub-step or -1, the pose there or at the end).")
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
      .def_rw("shield_horizon", &RobotConfig::shield_horizon,
              "The safety shield's look-ahead, s (0: off; needs a scan sensor; shield.hpp).")
      .def_rw("shield_margin", &RobotConfig::shield_margin)
      .def_rw("shield_reverse", &RobotConfig::shield_reverse)
      .def_rw("shield_escape", &RobotConfig::shield_escape)
      .def_rw("min_fraction", &RobotConfig::min_fraction)
      .def_rw("laser", &RobotConfig::laser)
      .def_rw("sensor", &RobotConfig::sensor,
              "The sensor's kind (a name of sensor_kinds()); '': 'laser' if laser.beams > 0, else 'rays'.")
      .def_rw("sensor_options", &RobotConfig::sensor_options,
              "The options of the sensor's kind (name -> number or string), checked against its specs.")
      .def_prop_rw("footprint", [](const RobotConfig& r) { return std::string(footprint_name(r.footprint)); },
                   [](RobotConfig& r, const std::string& name) { r.footprint = footprint_named(name.c_str()); },
                   "The body that collides: 'disc' (the disc of radius) or 'jackal' (its chassis and four wheels).")
      .def_prop_ro("footprint_boxes",
                   [](const RobotConfig& r) {
                     std::vector<std::array<double, 4>> out;
                     for (int k = 0; k < r.footprint.count; ++k) {
                       const BodyBox& b = r.footprint.boxes[static_cast<std::size_t>(k)];
                       out.push_back({b.x, b.y, b.half_x, b.half_y});
                     }
                     return out;
                   },
                   "The footprint's boxes (x, y, half_x, half_y) in the robot frame (x ahead); empty for the disc.")
      .def_prop_ro("circumradius", [](const RobotConfig& r) { return r.footprint.is_disc() ? r.radius : r.footprint.circumradius(); },
                   "The farthest point of the body from the centre.")
      .def_prop_rw("reverse", [](const RobotConfig& r) { return r.drive.reverse; },
                   [](RobotConfig& r, bool v) { r.drive.reverse = v; })
      .def_prop_rw("tau_v", [](const RobotConfig& r) { return r.drive.tau_v; },
                   [](RobotConfig& r, double v) { r.drive.tau_v = v; })
      .def_prop_rw("tau_omega", [](const RobotConfig& r) { return r.drive.tau_omega; },
                   [](RobotConfig& r, double v) { r.drive.tau_omega = v; })
      .def_prop_rw("latency", [](const RobotConfig& r) { return r.drive.latency; },
                   [](RobotConfig& r, int v) { r.drive.latency = v; })
      .def_prop_rw("slip", [](const RobotConfig& r) { return r.drive.slip; },
                   [](RobotConfig& r, double v) { r.drive.slip = v; })
      .def_prop_rw("icr_offset", [](const RobotConfig& r) { return r.drive.icr_offset; },
                   [](RobotConfig& r, double v) { r.drive.icr_offset = v; },
                   "The skid's instantaneous centre of rotation, m ahead of the centre (0: turns about the centre).")
      .def_prop_rw("drift_sigma", [](const RobotConfig& r) { return r.drive.drift_sigma; },
                   [](RobotConfig& r, double v) { r.drive.drift_sigma = v; },
                   "Seeded velocity noise on the body's x and y per period, sd drift_sigma * |omega| (0: none).")
      .def_rw("sensor_hz", &RobotConfig::sensor_hz,
              "The sensor's rate (readings at k / sensor_hz, the controller seeing the latest); 0: every control step.");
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
      .def_rw("clock_distance", &EpisodeOptions::clock_distance)
      .def_rw("profile", &EpisodeOptions::profile)
      .def_prop_rw("guidance",
                   [](const EpisodeOptions& o) {
                     const GuidanceMode g = o.guidance.mode;
                     return std::string(g == GuidanceMode::Path ? "path" : g == GuidanceMode::Costmap ? "costmap" : "goal");
                   },
                   [](EpisodeOptions& o, const std::string& g) {
                     if (g != "goal" && g != "path" && g != "costmap")
                       throw std::invalid_argument("guidance: expected 'goal', 'path' or 'costmap', got '" + g + "'");
                     o.guidance.mode = g == "path" ? GuidanceMode::Path : g == "costmap" ? GuidanceMode::Costmap : GuidanceMode::Goal;
                   })
      .def_prop_rw("obstacle_range", [](const EpisodeOptions& o) { return o.guidance.obstacle_range; },
                   [](EpisodeOptions& o, double v) { o.guidance.obstacle_range = v; })
      .def_prop_rw("raytrace_range", [](const EpisodeOptions& o) { return o.guidance.raytrace_range; },
                   [](EpisodeOptions& o, double v) { o.guidance.raytrace_range = v; })
      .def_prop_rw("inscribed_radius", [](const EpisodeOptions& o) { return o.guidance.inscribed_radius; },
                   [](EpisodeOptions& o, double v) { o.guidance.inscribed_radius = v; })
      .def_prop_rw("inflation_radius", [](const EpisodeOptions& o) { return o.guidance.inflation_radius; },
                   [](EpisodeOptions& o, double v) { o.guidance.inflation_radius = v; })
      .def_prop_rw("cost_scaling_factor", [](const EpisodeOptions& o) { return o.guidance.cost_scaling_factor; },
                   [](EpisodeOptions& o, double v) { o.guidance.cost_scaling_factor = v; })
      .def_prop_rw("replan_hz", [](const EpisodeOptions& o) { return o.guidance.replan_hz; },
                   [](EpisodeOptions& o, double v) { o.guidance.replan_hz = v; })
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

  m.def("sensor_kinds",
        []() {
          nb::list out;
          for (const SensorKind& k : sensor_kinds()) {
            nb::dict d;
            d["name"] = k.name;
            d["description"] = k.description;
            d["options"] = option_specs(k.options);
            out.append(d);
          }
          return out;
        },
        "The registered sensors (sensor.cpp): dicts of name, description and options (name, default, "
        "description, choices, min, max).");
  m.def("sensor_options",
        [](const RobotConfig& r) { return read_sensor_options(r).values(); }, "robot"_a,
        "robot.sensor_options checked against its kind's specs, with the defaults filled in.");
  m.def("sense",
        [](const World& w, std::array<double, 3> q, const RobotConfig& r, double noise_sigma, double dropout,
           std::uint64_t seed, std::uint64_t step) {
          nb::dict d;
          std::unique_ptr<Sensor> s;
          Observation obs;
          std::vector<double> range, obstacle, points;
          std::array<double, 3> rays{}, ray_obstacle{};
          std::array<double, 2> origin{};
          double heading = 0.0;
          {
            nb::gil_scoped_release release;
            s = make_sensor(r);
            SensorNoise noise;
            noise.sigma = noise_sigma;
            noise.dropout = dropout;
            SenseStep st;
            st.noise = &noise;
            st.seed = seed;
            st.step = step;
            st.ray_range = r.ray_range;
            s->sense(w, {q[0], q[1], q[2]}, st, obs);
            for (int i = 0; i < kNumRays; ++i) {
              rays[static_cast<std::size_t>(i)] = obs.rays.range[i];
              ray_obstacle[static_cast<std::size_t>(i)] = obs.rays.obstacle[i];
            }
            if (obs.scan) {
              range = obs.scan->range;
              obstacle.assign(obs.scan->obstacle.begin(), obs.scan->obstacle.end());
              for (const Vec2& p : obs.scan->points) points.insert(points.end(), {p.x, p.y});
              origin = pt(obs.scan->origin);
              heading = obs.scan->heading;
            }
          }
          d["kind"] = std::string(s->kind());
          d["rays"] = rays;
          d["ray_obstacles"] = ray_obstacle;
          d["scan_beams"] = s->scan_beams();
          d["scan_range"] = s->scan_range();
          if (obs.scan) {
            d["range"] = to_numpy(range);
            d["obstacle"] = to_numpy(obstacle);
            d["points"] = to_numpy(points, points.size() / 2, 2, true);
            d["origin"] = origin;
            d["heading"] = heading;
          }
          return d;
        },
        "world"_a, "pose"_a, "robot"_a, "noise_sigma"_a = 0.0, "dropout"_a = 0.0, "seed"_a = 0, "step"_a = 0,
        "One reading of robot's sensor (any registered kind) from pose (x, y, theta), with the episode's noise "
        "of (seed, step): a dict of kind, rays (the three normalised readings), ray_obstacles, scan_beams, "
        "scan_range and, for a scan sensor, range, obstacle (ids as floats; -1 = no return), points (the "
        "returns' world-frame hit points), origin and heading.");
  m.def("robot_presets",
        []() {
          std::vector<std::tuple<std::string, std::string, EpisodeOptions>> out;
          for (const RobotPreset& p : robot_presets()) out.emplace_back(p.name, p.description, p.options);
          return out;
        },
        "The named robots (robot_presets.hpp): (name, description, EpisodeOptions with the preset's values).");

  nb::class_<EpisodeResult>(m, "EpisodeResult")
      .def_prop_ro("outcome", [](const EpisodeResult& r) { return std::string(outcome_name(r.outcome)); })
      .def_ro("steps", &EpisodeResult::steps)
      .def_ro("time", &EpisodeResult::time)
      .def_ro("path_length", &EpisodeResult::path_length)
      .def_ro("shield_steps", &EpisodeResult::shield_steps)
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
      })
      .def_prop_ro("plans", [](const EpisodeResult& r) { return r.guidance.plans; },
                   "guidance='costmap': plans made (scheduled and triggered)")
      .def_prop_ro("triggered_plans", [](const EpisodeResult& r) { return r.guidance.triggered_plans; },
                   "guidance='costmap': plans triggered by a newly marked cell on the path")
      .def_prop_ro("failed_plans", [](const EpisodeResult& r) { return r.guidance.failed_plans; },
                   "guidance='costmap': plans that found no path")
      .def_prop_ro("expanded_cells", [](const EpisodeResult& r) { return r.guidance.expanded; },
                   "guidance='costmap': cells expanded by all plans")
      .def_prop_ro("profile", [](const EpisodeResult& r) {
        const StepProfile& p = r.profile;
        return std::array<double, 6>{p.scan, p.costmap, p.planning, p.control, p.collision, p.shield};
      }, "with profile=True: thread CPU seconds (scan, costmap, planning, control, collision, shield)");

  nb::class_<Costmap>(m, "Costmap",
                      "The sensed occupancy grid with inflation (docs/sim.md, Sensed costmap). Not shared "
                      "between threads.")
      .def("__init__",
           [](Costmap* c, double width, double height, double resolution, double obstacle_range,
              double raytrace_range, double inscribed_radius, double inflation_radius, double cost_scaling_factor) {
             new (c) Costmap();
             CostmapOptions o{resolution, obstacle_range, raytrace_range, inscribed_radius, inflation_radius,
                              cost_scaling_factor};
             c->reset(width, height, o);
           },
           "width"_a, "height"_a, "resolution"_a = 0.05, "obstacle_range"_a = 2.5, "raytrace_range"_a = 3.0,
           "inscribed_radius"_a = 0.267, "inflation_radius"_a = 0.30, "cost_scaling_factor"_a = 10.0)
      .def("update",
           [](Costmap& c, Pt origin, Arr2<const double> hits) {
             if (hits.shape(1) != 2) throw std::invalid_argument("hits: expected shape (n, 2)");
             std::vector<Vec2> h(hits.shape(0));
             for (std::size_t k = 0; k < h.size(); ++k) h[k] = {hits(k, 0), hits(k, 1)};
             c.update({origin[0], origin[1]}, h.data(), h.size());
           },
           "origin"_a, "hits"_a, "Clears along the beams from origin to each hit, then marks the hits.")
      .def_prop_ro("shape", [](const Costmap& c) { return std::array<int, 2>{c.ny(), c.nx()}; })
      .def("marked", [](const Costmap& c) {
        auto* v = new std::vector<std::uint8_t>(c.marked(), c.marked() + static_cast<std::size_t>(c.nx()) * c.ny());
        nb::capsule owner(v, [](void* p) noexcept { delete static_cast<std::vector<std::uint8_t>*>(p); });
        const std::size_t shape[2] = {static_cast<std::size_t>(c.ny()), static_cast<std::size_t>(c.nx())};
        return nb::ndarray<nb::numpy, std::uint8_t>(v->data(), 2, shape, owner);
      }, "(ny, nx) uint8: 1 where marked")
      .def("costs", [](const Costmap& c) {
        auto* v = new std::vector<std::uint8_t>(c.costs(), c.costs() + static_cast<std::size_t>(c.nx()) * c.ny());
        nb::capsule owner(v, [](void* p) noexcept { delete static_cast<std::vector<std::uint8_t>*>(p); });
        const std::size_t shape[2] = {static_cast<std::size_t>(c.ny()), static_cast<std::size_t>(c.nx())};
        return nb::ndarray<nb::numpy, std::uint8_t>(v->data(), 2, shape, owner);
      }, "(ny, nx) uint8: costmap_2d's costs (254 lethal, 253 inscribed, 0 free)");
  m.def("plan_on_costs",
        [](Arr2<const std::uint8_t> costs, int start, int goal) {
          const int ny = static_cast<int>(costs.shape(0)), nx = static_cast<int>(costs.shape(1));
          const long n = static_cast<long>(nx) * ny;
          if (start < 0 || start >= n) throw std::invalid_argument("start: not a cell of the grid");
          if (goal < 0 || goal >= n) throw std::invalid_argument("goal: not a cell of the grid");
          GridPlanner p;
          p.reset(nx, ny);
          const bool ok = p.plan(costs.data(), start, goal);
          return std::make_tuple(ok, p.cells(), p.cost(), p.expanded());
        },
        "costs"_a, "start"_a, "goal"_a,
        "The global planner on a (ny, nx) uint8 cost grid from cell start to cell goal (j * nx + i): "
        "(found, cells, cost, expanded).");

  bind_python_controllers(m);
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

  nb::class_<TrajectoryPlannerParams>(m, "TrajectoryPlannerParams",
                                      "base_local_planner's TrajectoryPlanner (DWA mode): the challenge's values.")
      .def(nb::init<>())
      .def_rw("max_vel_x", &TrajectoryPlannerParams::max_vel_x)
      .def_rw("min_vel_x", &TrajectoryPlannerParams::min_vel_x)
      .def_rw("max_vel_theta", &TrajectoryPlannerParams::max_vel_theta)
      .def_rw("min_vel_theta", &TrajectoryPlannerParams::min_vel_theta)
      .def_rw("min_in_place_vel_theta", &TrajectoryPlannerParams::min_in_place_vel_theta)
      .def_rw("acc_lim_x", &TrajectoryPlannerParams::acc_lim_x)
      .def_rw("acc_lim_theta", &TrajectoryPlannerParams::acc_lim_theta)
      .def_rw("escape_vel", &TrajectoryPlannerParams::escape_vel)
      .def_rw("sim_time", &TrajectoryPlannerParams::sim_time)
      .def_rw("sim_granularity", &TrajectoryPlannerParams::sim_granularity)
      .def_rw("angular_sim_granularity", &TrajectoryPlannerParams::angular_sim_granularity)
      .def_rw("vx_samples", &TrajectoryPlannerParams::vx_samples)
      .def_rw("vtheta_samples", &TrajectoryPlannerParams::vtheta_samples)
      .def_rw("sim_period", &TrajectoryPlannerParams::sim_period)
      .def_rw("pdist_scale", &TrajectoryPlannerParams::pdist_scale)
      .def_rw("gdist_scale", &TrajectoryPlannerParams::gdist_scale)
      .def_rw("occdist_scale", &TrajectoryPlannerParams::occdist_scale)
      .def_rw("meter_scoring", &TrajectoryPlannerParams::meter_scoring)
      .def_rw("heading_lookahead", &TrajectoryPlannerParams::heading_lookahead)
      .def_rw("oscillation_reset_dist", &TrajectoryPlannerParams::oscillation_reset_dist)
      .def_rw("escape_reset_dist", &TrajectoryPlannerParams::escape_reset_dist)
      .def_rw("escape_reset_theta", &TrajectoryPlannerParams::escape_reset_theta)
      .def_rw("half_length", &TrajectoryPlannerParams::half_length)
      .def_rw("half_width", &TrajectoryPlannerParams::half_width);
  nb::class_<MoveBaseParams>(m, "MoveBaseParams", "move_base's costmap, planner and recovery parameters.")
      .def(nb::init<>())
      .def_rw("local", &MoveBaseParams::local)
      .def_rw("resolution", &MoveBaseParams::resolution)
      .def_rw("obstacle_range", &MoveBaseParams::obstacle_range)
      .def_rw("raytrace_range", &MoveBaseParams::raytrace_range)
      .def_rw("inflation_radius", &MoveBaseParams::inflation_radius)
      .def_rw("cost_scaling_factor", &MoveBaseParams::cost_scaling_factor)
      .def_rw("local_window", &MoveBaseParams::local_window)
      .def_rw("planner_frequency", &MoveBaseParams::planner_frequency)
      .def_rw("controller_patience", &MoveBaseParams::controller_patience)
      .def_rw("planner_patience", &MoveBaseParams::planner_patience)
      .def_rw("recovery_behavior_enabled", &MoveBaseParams::recovery_behavior_enabled)
      .def_rw("clearing_rotation_allowed", &MoveBaseParams::clearing_rotation_allowed)
      .def_rw("conservative_reset_dist", &MoveBaseParams::conservative_reset_dist)
      .def_rw("aggressive_reset_dist", &MoveBaseParams::aggressive_reset_dist)
      .def_rw("reset_clears", &MoveBaseParams::reset_clears)
      .def_rw("rotate_sim_granularity", &MoveBaseParams::rotate_sim_granularity)
      .def_rw("rotate_tolerance", &MoveBaseParams::rotate_tolerance);
  nb::class_<MoveBase, Controller>(m, "MoveBase").def(nb::init<MoveBaseParams>(), "params"_a);

  // The registry of native controllers (controller_registry.hpp): a new kind needs no binding.
  m.def("controller_kinds", []() {
    nb::list out;
    for (const ControllerKind& k : controller_kinds()) {
      nb::list opts;
      for (const core::OptionSpec& o : k.options) opts.append(spec_dict(o));
      nb::dict d;
      d["name"] = k.name;
      d["description"] = k.description;
      d["options"] = opts;
      out.append(d);
    }
    return out;
  }, "The native controller kinds: [{name, description, options: [{name, default, description, choices, min, max}]}].");
  m.def("make_controller",
        [](const std::string& name, const core::Options& options) { return make_controller(name, options); },
        "name"_a, "options"_a = core::Options{},
        "A new native controller of a registry kind (ValueError naming an unknown kind or a bad option).");
  m.def("probe_controller",
        [](const Controller& controller, const RobotConfig& robot, Pt start, Pt goal, double start_heading,
           const std::vector<PyObservation>& observations, const Map* map) {
          EpisodeContext ctx;
          ctx.map = map;
          ctx.robot = robot;
          ctx.start = {start[0], start[1]};
          ctx.goal = {goal[0], goal[1]};
          ctx.start_heading = start_heading;
          nb::gil_scoped_release release;  // a Python controller's calls take it again
          return probe_controller(controller, ctx, observations);
        },
        "controller"_a, "robot"_a, "start"_a, "goal"_a, "start_heading"_a, "observations"_a,
        "map"_a = nb::none(),
        "Tests: a clone of the controller reset for this robot (and map, or None), then commanded once per "
        "observation in order; the commands (cpp/iaofc/sim/controller_probe.hpp).");
  m.def("trajectory_planner_best",
        [](Arr2<const std::uint8_t> cost, double res, Arr2<const double> plan, std::array<double, 3> pose, double vx,
           double vth, const TrajectoryPlannerParams& p) {
          if (plan.shape(1) != 2) throw std::invalid_argument("plan: expected an (n, 2) array");
          if (!(std::isfinite(res) && res > 0)) throw std::invalid_argument("res: must be > 0");
          const int ny = static_cast<int>(cost.shape(0)), nx = static_cast<int>(cost.shape(1));
          const std::size_t n = plan.shape(0);
          std::vector<Vec2> pts(n);
          for (std::size_t k = 0; k < n; ++k) pts[k] = {plan(k, 0), plan(k, 1)};
          nb::gil_scoped_release release;
          CostWindow w;
          w.cost = cost.data();
          w.stride = nx;
          w.nx = nx;
          w.ny = ny;
          w.res = res;
          TrajectoryPlanner tp;
          tp.reset(p, nx, ny, n);
          tp.set_plan(pts.data(), n);
          const Pose q{pose[0], pose[1], pose[2]};
          tp.compute_maps(w, q);
          const Trajectory t = tp.find_best(w, q, vx, vth);
          return std::make_tuple(t.vx, t.vth, t.cost);
        },
        "cost"_a, "res"_a, "plan"_a, "pose"_a, "vx"_a, "vth"_a, "params"_a,
        "One cycle of the move_base baseline's local planner from a fresh state on a cost grid (ny, nx) of "
        "cells res wide with the origin at (0, 0): (vx, vtheta, cost) of its choice (cost < 0: none legal).");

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
            res = interruptible([&] {
              return run_batch(maps, ctrls, batch_jobs(ctrls.size(), maps.size(), seeds), o, threads,
                               want_traces ? &traces : nullptr);
            });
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
            res = interruptible([&] { return run_batch(maps, ctrls, jobs, o, threads, want_traces ? &traces : nullptr); });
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
             const optim::BusyFlag::Hold hold(env.busy(), "VectorEnv");  // taken before the GIL is released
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
             const optim::BusyFlag::Hold hold(env.busy(), "VectorEnv");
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
             const optim::BusyFlag::Hold hold(env.busy(), "VectorEnv");  // taken before the GIL is released
             nb::gil_scoped_release release;
             env.step(actions.data());
           },
           "actions"_a, "One step of every environment into the bound arrays (GIL released).")
      .def("done", [](const VectorEnv& e, int i) { return idle(e).done(i); }, "index"_a)
      .def("map_index", [](const VectorEnv& e, int i) { return idle(e).map_index(i); }, "index"_a)
      .def("episode_seed", [](const VectorEnv& e, int i) { return idle(e).episode_seed(i); }, "index"_a)
      .def("pose", [](const VectorEnv& e, int i) {
             const Pose p = idle(e).pose(i);
             return std::array<double, 3>{p.x, p.y, p.theta};
           }, "index"_a)
      .def("result", [](const VectorEnv& e, int i) { return idle(e).result(i); }, "index"_a)
      .def("episodes",
           [](const VectorEnv& e, Arr1<std::int64_t> maps, Arr1<std::uint64_t> seeds) {
             need_shape(maps, "maps", static_cast<std::size_t>(e.num_envs()));
             need_shape(seeds, "seeds", static_cast<std::size_t>(e.num_envs()));
             idle(e).episodes(maps.data(), seeds.data());
           },
           "maps"_a, "seeds"_a, "Writes every environment's map index and episode seed.")
      .def("set_tracing",
           [](VectorEnv& e, bool on) {
             const optim::BusyFlag::Hold hold(e.busy(), "VectorEnv");
             e.set_tracing(on);
           },
           "on"_a)
      .def("trace", [](const VectorEnv& e, int i) -> nb::object {
             const Trace* t = idle(e).trace(i);
             return t ? nb::object(trace_dict(*t)) : nb::none();
           }, "index"_a);
}

}  // namespace iaofc::bind
