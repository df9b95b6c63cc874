// Dynamic Window Approach baseline (Fox, Burgard, Thrun 1997) on the same three rays:
// samples (v, omega) reachable within one period, rolls each out over a horizon and scores
// goal heading, clearance to remembered hit points and speed.
#pragma once
#include <cmath>

#include "iaofc/sim/controller.hpp"
#include "iaofc/sim/nearest_points.hpp"
#include "iaofc/sim/obstacle_memory.hpp"

namespace iaofc::sim {

// NaN (the default of the lengths, speeds and rates) = derived from the robot at reset:
// v_accel = robot.v_accel if finite, else 2 v_max; omega_accel = robot.omega_accel if finite,
// else 5 omega_max; clearance_cap = 8 radius; safety_margin = 0.6 radius. The paper's robot
// (radius 5, v_max 30, omega_max 2) gets 60, 10, 40 and 3 exactly, as before.
struct DWAParams {
  double v_accel = NAN;          // units/s^2 (the window half-width is accel * dt)
  double omega_accel = NAN;      // rad/s^2
  double horizon = 1.5;          // s of simulated motion per candidate
  int v_samples = 5;
  int omega_samples = 15;
  double heading_weight = 1.0;   // goal heading after the horizon, in [0, 1]
  double clearance_weight = 1.2; // clearance, saturating at clearance_cap
  double velocity_weight = 0.3;  // v / v_max
  double clearance_cap = NAN;    // units
  double safety_margin = NAN;    // extra units beyond the radius a rollout must keep
  int memory_steps = 25;         // steps of ray hits remembered
};

class DWA : public Controller {
 public:
  explicit DWA(DWAParams p = {});  // throws std::invalid_argument naming a bad parameter
  void reset(const EpisodeContext& ctx) override;
  Command command(const Observation& obs) override;
  std::unique_ptr<Controller> clone() const override;
  std::string name() const override { return "DWA"; }
  const DWAParams& params() const { return p_; }
  // The parameters with the robot's derived values filled in (reset).
  const DWAParams& effective_params() const { return e_; }

 private:
  DWAParams p_, e_;
  RobotConfig robot_;
  ObstacleMemory memory_;
  std::vector<Vec2> near_;  // scratch, reserved in reset()
  NearestPoints nearest_;  // near_'s exact nearest distances (command)
  // Per (omega sample, rollout step): the time, heading and the trigonometric factors of
  // integrate_unicycle's position, once computed (command).
  struct ArcStep {
    double t, theta, dx, dy;
    bool straight, ready;
  };
  std::vector<ArcStep> arc_;
  // Per step of one rollout, a lower bound of its pose's distance to the nearest point (command).
  std::vector<double> roll_lb_;
};

}  // namespace iaofc::sim
