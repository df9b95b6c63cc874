#include "iaofc/sim/sensor.hpp"

#include <cstring>

namespace iaofc::sim {

const char* sensor_kind(const RobotConfig& robot) { return robot.laser.enabled() ? "laser" : "rays"; }

std::unique_ptr<Sensor> make_sensor(const RobotConfig& robot) {
  std::unique_ptr<Sensor> s = std::strcmp(sensor_kind(robot), "laser") == 0 ? make_laser_sensor() : make_ray_sensor();
  s->configure(robot);
  return s;
}

}  // namespace iaofc::sim
