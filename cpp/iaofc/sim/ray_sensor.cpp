// The paper's three rays (World::sense) with the seeded noise of sensors.hpp.
#include "iaofc/sim/sensor.hpp"
#include "iaofc/sim/world.hpp"

namespace iaofc::sim {
namespace {

class RaySensor final : public Sensor {
 public:
  const char* kind() const override { return "rays"; }
  void configure(const RobotConfig& robot) override {
    (void)read_sensor_options(robot);  // it takes none: names any given
    robot_ = robot;
  }
  void sense(const World& world, const Pose& q, const SenseStep& s, Observation& obs) override {
    obs.rays = world.sense(q, robot_, s.trig);
    apply_sensor_noise(obs.rays, *s.noise, s.seed, s.step);
  }
  int scan_beams() const override { return 0; }
  double scan_range() const override { return robot_.ray_range; }

 private:
  RobotConfig robot_;
};

}  // namespace

// No options: the rays are configured by RobotConfig's ray_range and ray_angle_deg.
SensorKind ray_sensor_kind() {
  return {"rays", "the paper's three rays (left-front, front, right-front) from the rim, up to ray_range", {},
          [] { return std::unique_ptr<Sensor>(std::make_unique<RaySensor>()); }};
}

}  // namespace iaofc::sim
