// The paper's three rays (World::sense) with the seeded noise of sensors.hpp.
#include "iaofc/sim/sensor.hpp"
#include "iaofc/sim/world.hpp"

namespace iaofc::sim {
namespace {

class RaySensor final : public Sensor {
 public:
  const char* kind() const override { return "rays"; }
  void configure(const RobotConfig& robot) override { robot_ = robot; }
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

std::unique_ptr<Sensor> make_ray_sensor() { return std::make_unique<RaySensor>(); }

}  // namespace iaofc::sim
