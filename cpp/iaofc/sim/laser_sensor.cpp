// The planar laser (LaserScanner) as a sensor: the whole scan, and the three readings as the
// minima over three sectors of it.
#include "iaofc/sim/sensor.hpp"
#include "iaofc/sim/world.hpp"

namespace iaofc::sim {
namespace {

class LaserSensor final : public Sensor {
 public:
  const char* kind() const override { return "laser"; }
  void configure(const RobotConfig& b) override {
    (void)read_sensor_options(b);  // it takes none: names any given
    // The scanner (beam directions, rim distances) is rebuilt only when its geometry changes.
    const RobotConfig& a = robot_;
    const bool same = have_ && a.radius == b.radius && a.ray_angle_deg == b.ray_angle_deg &&
                      a.laser.beams == b.laser.beams && a.laser.fov_deg == b.laser.fov_deg &&
                      a.laser.range == b.laser.range && a.laser.offset == b.laser.offset &&
                      a.laser.sector_deg == b.laser.sector_deg;
    if (!same) {
      scanner_ = LaserScanner(b);
      have_ = true;
      const auto n = static_cast<std::size_t>(b.laser.beams);
      scan_.range.reserve(n);
      scan_.obstacle.reserve(n);
      scan_.points.reserve(n);
    }
    robot_ = b;
  }
  void sense(const World& world, const Pose& q, const SenseStep& s, Observation& obs) override {
    // The scan's noise is noise_sigma in units of ray_range (what the controller's readings
    // are normalised by), so the three inputs see the same noise as the rays would.
    scanner_.scan(world.laser_scene(), world, q, scan_);
    scanner_.apply_noise(scan_, s.noise->sigma * s.ray_range, s.noise->dropout, s.seed, s.step);
    scanner_.hit_points(scan_);
    obs.rays = scanner_.sectors(scan_, s.ray_range);
    obs.scan = &scan_;
  }
  int scan_beams() const override { return robot_.laser.beams; }
  double scan_range() const override { return robot_.laser.range; }

 private:
  RobotConfig robot_;
  bool have_ = false;
  LaserScanner scanner_;
  LaserScan scan_;
};

}  // namespace

// No options: the laser is configured by RobotConfig::laser (beams, fov_deg, range, offset,
// sector_deg), which the robot presets and the Python keywords set.
SensorKind laser_sensor_kind() {
  return {"laser", "a planar laser scanner: laser.beams beams evenly over laser.fov_deg (the three readings: "
                   "sector minima)", {},
          [] { return std::unique_ptr<Sensor>(std::make_unique<LaserSensor>()); }};
}

}  // namespace iaofc::sim
