#include "iaofc/sim/sensor.hpp"

#include <stdexcept>

namespace iaofc::sim {

// Each kind's SensorKind, defined in its own .cpp (a new kind: its declaration here and its
// line in the table below).
SensorKind ray_sensor_kind();
SensorKind laser_sensor_kind();
SensorKind depth_row_sensor_kind();

const std::vector<SensorKind>& sensor_kinds() {
  static const std::vector<SensorKind> kinds = {
      ray_sensor_kind(),
      laser_sensor_kind(),
      depth_row_sensor_kind(),
  };
  return kinds;
}

const SensorKind& sensor_kind_named(const std::string& name) {
  for (const SensorKind& k : sensor_kinds())
    if (k.name == name) return k;
  std::string list;
  for (const SensorKind& k : sensor_kinds()) list += " '" + k.name + "'";
  throw std::invalid_argument("sensor: unknown kind '" + name + "'; kinds:" + list);
}

const char* sensor_kind(const RobotConfig& robot) {
  if (!robot.sensor.empty()) return sensor_kind_named(robot.sensor).name.c_str();
  return robot.laser.enabled() ? "laser" : "rays";
}

core::OptionReader read_sensor_options(const RobotConfig& robot) {
  const SensorKind& k = sensor_kind_named(sensor_kind(robot));
  return core::OptionReader("sensor '" + k.name + "'", k.options, robot.sensor_options);
}

std::unique_ptr<Sensor> make_sensor(const RobotConfig& robot) {
  std::unique_ptr<Sensor> s = sensor_kind_named(sensor_kind(robot)).make();
  s->configure(robot);
  return s;
}

}  // namespace iaofc::sim
