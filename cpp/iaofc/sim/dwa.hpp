// Dynamic Window Approach baseline (Fox, Burgard, Thrun 1997) on the same three rays:
// samples (v, omega) reachable within one period, rolls each out over a horizon and scores
// goal heading, clearance to remembered hit points and speed.
#pragma once
#include "iaofc/sim/controller.hpp"
#include "iaofc/sim/obstacle_memory.hpp"

namespace iaofc::sim {

struct DWAParams {
  double v_accel = 60.0;         // units/s^2 (the window half-width is accel * dt)
  double omega_accel = 10.0;     // rad/s^2
  double horizon = 1.5;          // s of simulated motion per candidate
  int v_samples = 5;
  int omega_samples = 15;
  double heading_weight = 1.0;   // goal heading after the horizon, in [0, 1]
  double clearance_weight = 1.2; // clearance, saturating at clearance_cap
  double velocity_weight = 0.3;  // v / v_max
  double clearance_cap = 40.0;   // units
  double safety_margin = 3.0;    // extra units beyond the radius a rollout must keep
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

 private:
  DWAParams p_;
  RobotConfig robot_;
  ObstacleMemory memory_;
  std::vector<Vec2> near_;  // scratch, reserved in reset()
};

}  // namespace iaofc::sim
