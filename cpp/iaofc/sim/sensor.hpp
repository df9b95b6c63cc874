// The sensor seam: what turns the World seen from the robot's pose into an Observation.
//
// Every sensor writes the controller's three readings (Observation::rays: the paper's inputs
// DLF, DF, DRF with the obstacle each saw), so the fuzzy controllers run on any sensor. A scan
// sensor also writes a whole scan (Observation::scan: per beam the range from the sensor and the
// obstacle, and the world-frame hit points of the returns): the baselines (DWA, APF) plan on a
// scan's points directly, and on the three readings' remembered hits when there is none; the
// vector environment appends the scan's ranges over scan_range() to its observation rows.
//
// A sensor is configured by the episode's RobotConfig (its fields for that sensor); the episode
// stepper makes one (make_sensor) and calls configure() at every reset and sense() once per
// control step: one virtual call per step, nothing allocated per step.
//
// Adding a sensor: one .cpp with its class and a make_* function declared here, its case in
// make_sensor (sensor.cpp) and its fields in RobotConfig; its binding and a test.
#pragma once
#include <cstdint>
#include <memory>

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
  // "rays" or "laser" (the kinds make_sensor knows).
  virtual const char* kind() const = 0;
  // At each episode's reset: takes the robot's configuration for this sensor, rebuilding only
  // what changed. May allocate. Throws std::invalid_argument naming a bad option.
  virtual void configure(const RobotConfig& robot) = 0;
  // Writes obs.rays and, for a scan sensor, obs.scan (pointing into this sensor, valid until the
  // next sense or configure). Must not allocate (after the first scan of a configuration) or throw
  // (except std::invalid_argument for a non-finite pose).
  virtual void sense(const World& world, const Pose& q, const SenseStep& s, Observation& obs) = 0;
  // Beams of the scan written (0: no scan), and the largest range a beam reads.
  virtual int scan_beams() const = 0;
  virtual double scan_range() const = 0;
};

// The kind robot's configuration names: "laser" if robot.laser.beams > 0, else "rays".
const char* sensor_kind(const RobotConfig& robot);
// A sensor of that kind, configured for robot (throws std::invalid_argument naming a bad option).
std::unique_ptr<Sensor> make_sensor(const RobotConfig& robot);

// The two sensors (ray_sensor.cpp, laser_sensor.cpp), unconfigured.
std::unique_ptr<Sensor> make_ray_sensor();
std::unique_ptr<Sensor> make_laser_sensor();

}  // namespace iaofc::sim
