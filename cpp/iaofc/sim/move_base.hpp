// The BARN challenge's baseline: ROS move_base with TrajectoryPlannerROS in DWA mode and navfn, under
// the challenge's parameters (docs/barn.md, "move_base baseline"), as a Controller.
//
// Each control cycle (one command() call; the laser's scan is required):
// - its own costmap (costmap_2d's obstacle and inflation layers, Costmap): marked and cleared by the
//   scan, inflated for the padded footprint (inscribed radius = its half-width, 0.265 m; inflation
//   0.30 m). The global and the local costmap are built by the same layers from the same scan, so one
//   grid serves both: the local planner reads the 10 x 10 m window centred on the robot's cell;
// - the global planner (navfn: GridPlanner, Dijkstra's costs) replans from the robot to the goal at
//   planner_frequency;
// - move_base's state machine: PLANNING (zero velocity until a plan exists), CONTROLLING (the
//   TrajectoryPlanner on the plan's part within 5 m, pruned to the points from 1 m before the robot;
//   no legal command: back to PLANNING with zero velocity, or after controller_patience s without a
//   legal command, CLEARING), CLEARING (the recovery behaviours in turn: conservative reset,
//   in-place rotation, aggressive reset, in-place rotation; after the last, move_base aborts and the
//   robot stands still). A plan that fails for planner_patience s while PLANNING also starts
//   CLEARING. A legal command (a plan) after a controller (planner) failure restarts the recoveries.
// - The rotate recovery turns a full circle counter-clockwise at sqrt(2 acc dist_left) clamped to
//   [min_in_place_vel_theta, max_vel_theta], stopping early if the footprint would touch a lethal
//   cell anywhere on the rest of the circle (checked every cycle).
// The odometry velocity the planner starts from is the robot's measured motion over the last
// period (the pose's change), not the last command. reset() allocates; command() does not.
#pragma once
#include <vector>

#include "iaofc/sim/controller.hpp"
#include "iaofc/sim/costmap.hpp"
#include "iaofc/sim/grid_planner.hpp"
#include "iaofc/sim/trajectory_planner.hpp"

namespace iaofc::sim {

struct MoveBaseParams {
  TrajectoryPlannerParams local;  // base_local_planner_params.yaml and the padded footprint
  // costmap_common_params.yaml and local_costmap_params.yaml.
  double resolution = 0.05;
  double obstacle_range = 2.5, raytrace_range = 3.0;
  double inflation_radius = 0.30;
  double cost_scaling_factor = 10.0;  // costmap_2d's default (the challenge's files set none)
  double local_window = 10.0;         // the local costmap's side, m
  // move_base_params.yaml.
  double planner_frequency = 20.0;
  double controller_patience = 15.0, planner_patience = 5.0;
  bool recovery_behavior_enabled = true, clearing_rotation_allowed = true;
  // ClearCostmapRecovery's squares: conservative_reset_dist 3.0 (move_base's default), aggressive
  // 4 x circumscribed_radius (move_base's default parameter 0.46).
  double conservative_reset_dist = 3.0, aggressive_reset_dist = 1.84;
  // Whether the costmap resets clear anything: ClearCostmapRecovery clears only layers named
  // "obstacles" (its default layer_names) and the challenge's obstacle layer is "obstacles_layer",
  // so in the challenge they clear nothing (false). true: they forget the marks outside the square.
  bool reset_clears = false;
  // RotateRecovery (reading TrajectoryPlannerROS's acc_lim_theta, max_vel_theta,
  // min_in_place_vel_theta and yaw_goal_tolerance): its granularity in rad.
  double rotate_sim_granularity = 0.017;
  double rotate_tolerance = 0.157;
};

class MoveBase : public Controller {
 public:
  explicit MoveBase(MoveBaseParams p = {});  // throws std::invalid_argument naming a bad parameter
  // Throws std::invalid_argument without a scan sensor (the laser) or a map.
  void reset(const EpisodeContext& ctx) override;
  Command command(const Observation& obs) override;
  std::unique_ptr<Controller> clone() const override;
  std::string name() const override { return "move_base"; }
  const MoveBaseParams& params() const { return p_; }

  enum class State { Planning, Controlling, Clearing, Aborted };
  State state() const { return state_; }
  int recovery_index() const { return recovery_index_; }
  int recoveries_run() const { return recoveries_run_; }  // recovery behaviours started this episode
  const Costmap& costmap() const { return costmap_; }
  const std::vector<Vec2>& plan() const { return plan_; }

 private:
  bool make_plan(Vec2 pos);
  CostWindow window(Vec2 pos) const;
  // One cycle of the recovery behaviour at recovery_index_; true when it has finished.
  bool recover(const Observation& obs, Command& out);
  MoveBaseParams p_;
  EpisodeContext ctx_;
  Costmap costmap_;
  GridPlanner planner_;
  TrajectoryPlanner local_;
  std::vector<Vec2> plan_, cut_;
  std::size_t plan_start_ = 0;
  State state_ = State::Planning;
  enum class Trigger { Planning, Controlling } trigger_ = Trigger::Planning;
  int recovery_index_ = 0, recoveries_run_ = 0;
  double last_valid_plan_ = 0.0, last_valid_control_ = 0.0, next_plan_ = 0.0;
  bool have_plan_ = false;
  // The rotate recovery in progress.
  bool rotating_ = false, got_180_ = false;
  double start_angle_ = 0.0;
  // Odometry: the last cycle's pose.
  Pose prev_pose_;
  bool have_prev_ = false;
};

}  // namespace iaofc::sim
