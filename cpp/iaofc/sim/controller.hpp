// The controller interface the episode loop drives: the IT2 and type-1 fuzzy controllers
// and the DWA / APF baselines all see the same Observation and return a Command.
#pragma once
#include <limits>
#include <memory>
#include <string>

#include "iaofc/sim/geometry.hpp"
#include "iaofc/sim/laser.hpp"
#include "iaofc/sim/robot.hpp"
#include "iaofc/sim/sensors.hpp"

namespace iaofc::sim {

struct Map;

// What a controller knows at the start of an episode.
struct EpisodeContext {
  const Map* map = nullptr;
  RobotConfig robot;
  Vec2 start, goal;
  double start_heading = 0.0;
  int scan_beams = 0;  // beams of the scan each observation will carry (0: none)
};

// What a controller sees at each step (the paper's controller inputs, plus the pose and
// the raw readings the baselines need).
struct Observation {
  int step = 0;
  double time = 0.0;
  Pose pose;
  Vec2 goal;
  RayReadings rays;        // range[kRayLeft] = DLF, [kRayFront] = DF, [kRayRight] = DRF
  double angle_goal = 0.0;     // -wrap(bearing - theta) / pi in [-1, 1]; < 0: goal on the left
  double distance_goal = 1.0;  // distance / initial distance, clipped to [0, 1]
  double turn = 0.0;           // -1 left, +1 right, 0 (see docs/sim.md, Turn)
  double v = 0.0, omega = 0.0; // the previous command (0 at step 0)
  const LaserScan* scan = nullptr;  // the whole scan of a scan sensor (the laser), else null (sensor.hpp)
  double dfront() const { return rays.range[kRayFront]; }
  double dleft() const { return rays.range[kRayLeft]; }
  double dright() const { return rays.range[kRayRight]; }
};

struct Command {
  double v = 0.0;      // units/s (clamped to [0, v_max] by the loop; [-v_max, v_max] with reverse)
  double omega = 0.0;  // rad/s, counter-clockwise (clamped to [-omega_max, omega_max])
  double steer = std::numeric_limits<double>::quiet_NaN();  // fuzzy controllers' Steer
};

// Thread-safety: one instance per thread. clone() gives an independent copy (the batch
// runner clones a prototype per thread); reset() starts a new episode. Python subclasses
// (iaofc.sim.Controller) are reached through bindings/sim.cpp's trampoline, which takes the GIL.
class Controller {
 public:
  virtual ~Controller() = default;
  virtual void reset(const EpisodeContext& ctx) = 0;
  // Must not allocate or throw (hot path). A Python controller (the trampoline of
  // bindings/sim.cpp) may throw: run_episode lets it propagate, run_batch rethrows it after its region.
  virtual Command command(const Observation& obs) = 0;
  virtual std::unique_ptr<Controller> clone() const = 0;
  virtual std::string name() const = 0;
};

}  // namespace iaofc::sim
