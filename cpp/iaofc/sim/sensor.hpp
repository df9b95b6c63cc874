// The sensor seam: what turns the World seen from the robot's pose into an Observation.
//
// Every sensor writes the controller's three readings (Observation::rays: the paper's inputs
// DLF, DF, DRF with the obstacle each saw), so the fuzzy controllers run on any sensor. A scan
// sensor also writes a whole scan (Observation::scan: per beam the range from the sensor and the
// obstacle, and the world-frame hit points of the returns): the baselines (DWA, APF) plan on a
// scan's points directly, and on the three readings' remembered hits when there is none; the
// vector environment appends the scan's ranges over scan_range() to its observation rows.
//
// A sensor is configured by the episode's RobotConfig: RobotConfig::sensor names its kind in the
// registry (sensor_kinds(), sensor.cpp) and RobotConfig::sensor_options holds that kind's named
// options, checked against the kind's OptionSpecs (read_sensor_options). The episode stepper makes
// one (make_sensor) and calls configure() at every reset and sense() once per control step: one
// virtual call per step, nothing allocated per step.
//
// Adding a sensor (docs/development.md, "Extending iaofc"): its own .cpp (the class and a
// function returning its SensorKind), one line in sensor.cpp's registry (with that function's
// declaration beside it), a test and its row in docs/sim.md. Nothing here, in RobotConfig, the
// bindings or Python changes: they read the registry.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "iaofc/core/options.hpp"
#include "iaofc/sim/controller.hpp"

namespace iaofc::sim {

class World;

// What a sensor needs of the step besides the pose.
struct SenseStep {
  const SensorNoise* noise = nullptr;  // the episode's sensor noise
  std::uint64_t seed = 0;              // the episode's noise seed
  std::uint64_t step = 0;              // the control step (keys the noise draws)
  double ray_range = 1.0;              // the readings' normalisation (RobotConfig::ray_range)
  // sin and cos of the pose's heading if the caller has them (see World::sense), else filled.
  HeadingTrig* trig = nullptr;
};

class Sensor {
 public:
  virtual ~Sensor() = default;
  // Its kind's name in the registry.
  virtual const char* kind() const = 0;
  // At each episode's reset: takes the robot's configuration for this sensor (its fields and
  // read_sensor_options(robot)), rebuilding only what changed. May allocate. Throws
  // std::invalid_argument naming a bad option.
  virtual void configure(const RobotConfig& robot) = 0;
  // Writes obs.rays and, for a scan sensor, obs.scan (pointing into this sensor, valid until the
  // next sense or configure). Must not allocate (after the first scan of a configuration) or throw
  // (except std::invalid_argument for a non-finite pose).
  virtual void sense(const World& world, const Pose& q, const SenseStep& s, Observation& obs) = 0;
  // Beams of the scan written (0: no scan), and the largest range a beam reads.
  virtual int scan_beams() const = 0;
  virtual double scan_range() const = 0;
};

// A kind of sensor as the registry holds it: its name, one line on it, the options it takes
// (RobotConfig::sensor_options) and a factory of unconfigured sensors.
struct SensorKind {
  std::string name;
  std::string description;
  std::vector<core::OptionSpec> options;
  std::unique_ptr<Sensor> (*make)() = nullptr;
};

// Every registered kind, in the registry's order ("rays", "laser", ...).
const std::vector<SensorKind>& sensor_kinds();
// The kind of that name; std::invalid_argument naming it and the kinds if there is none.
const SensorKind& sensor_kind_named(const std::string& name);
// The kind robot's configuration names: robot.sensor if set (checked), else "laser" if
// robot.laser.beams > 0, else "rays".
const char* sensor_kind(const RobotConfig& robot);
// robot.sensor_options checked against its kind's specs, defaults filled in (owner "sensor
// '<name>'" in the messages: std::invalid_argument for an unknown option or a bad value).
core::OptionReader read_sensor_options(const RobotConfig& robot);
// A sensor of robot's kind, configured for robot (throws std::invalid_argument naming a bad
// kind or option).
std::unique_ptr<Sensor> make_sensor(const RobotConfig& robot);

}  // namespace iaofc::sim
