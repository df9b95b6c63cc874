// The local planner of the move_base baseline: base_local_planner's TrajectoryPlanner in DWA mode
// (ROS navigation, melodic), re-implemented from its documented behaviour (docs/barn.md, "move_base
// baseline"). Each control cycle it rolls out sampled (v, omega) pairs over sim_time on a window of
// a costmap and picks the cheapest legal one:
//
// - Maps (MapGrid): per window cell, the 4-connected distance in cells to the nearest cell of the
//   global plan ("path map") and to the local goal, the last plan point inside the window ("goal
//   map"). Cells of cost >= 253 (inscribed, lethal) stop the propagation and get obstacle_costs()
//   (the window's cell count); cells never reached get obstacle_costs() + 1. The cells under the
//   robot's footprint are never obstacles of the path map.
// - A rollout of (vx_samp, vth_samp) from (x, y, theta, vx, vth): num_steps = round(max(|vx_samp|
//   sim_time / sim_granularity, |vth_samp| / angular_sim_granularity)) (at least 1) points of dt =
//   sim_time / num_steps, the velocities moving towards the sample by at most acc * dt a point, the
//   pose advanced by Euler steps. Every point must be inside the window, its padded footprint's
//   outline (Bresenham lines between the corners, both ends) must touch no lethal cell (else cost
//   -1), and its path and goal distances must be below obstacle_costs() (else -2).
// - Its cost: pdist_scale * res * path_dist + gdist_scale * res * goal_dist (of its last point;
//   meter_scoring) + occdist_scale * (the largest footprint-outline or centre cost over its points).
// - Sampling: vx_samples speeds over the dynamic window [max(min_vel_x, vx - acc_x period),
//   max(min(max_vel_x, vx + acc_x period), min_vel_x)], each with omega 0 and vtheta_samples - 1
//   turn rates over [max(min_vel_th, vth - acc_th period), min(max_vel_th, vth + acc_th period)];
//   then vtheta_samples in-place rotations (|omega| >= min_in_place_vel_theta), taken when legal,
//   no dearer, and their heading_lookahead point is nearer the local goal (with the stuck_left /
//   stuck_right guards against oscillation); if nothing is legal, a straight escape at escape_vel
//   (escaping: no forward samples until the robot has moved escape_reset_dist or turned
//   escape_reset_theta).
// Allocation: reset() sizes everything for a window; set_plan() and find_best() do not allocate.
#pragma once
#include <cstdint>
#include <vector>

#include "iaofc/sim/geometry.hpp"
#include "iaofc/sim/robot.hpp"

namespace iaofc::sim {

// A rectangle of cells of a cost grid: grid cell (i, j) covers [i res, (i + 1) res) x [j res,
// (j + 1) res) and has cost[j * stride + i]; the window holds i in [i0, i0 + nx), j in [j0, j0 + ny).
struct CostWindow {
  const std::uint8_t* cost = nullptr;
  int stride = 0;
  int i0 = 0, j0 = 0, nx = 0, ny = 0;
  double res = 0.05;
  // Window cell of a point (false outside the window).
  bool cell(double x, double y, int& ci, int& cj) const;
  std::uint8_t at(int ci, int cj) const { return cost[static_cast<std::size_t>(cj + j0) * stride + (ci + i0)]; }
};

struct TrajectoryPlannerParams {
  double max_vel_x = 0.5, min_vel_x = 0.1;
  double max_vel_theta = 1.57, min_vel_theta = -1.57;
  double min_in_place_vel_theta = 0.314;
  double acc_lim_x = 10.0, acc_lim_theta = 20.0;
  double escape_vel = -0.5;
  double sim_time = 2.0, sim_granularity = 0.02, angular_sim_granularity = 0.02;
  int vx_samples = 6, vtheta_samples = 20;
  double sim_period = 0.05;  // 1 / controller_frequency: the dynamic window's half-width in time
  double pdist_scale = 0.75, gdist_scale = 1.0, occdist_scale = 0.1;
  bool meter_scoring = true;  // the distances in metres (scales times the resolution)
  double heading_lookahead = 0.325;
  double oscillation_reset_dist = 0.05, escape_reset_dist = 0.1, escape_reset_theta = 0.1;
  // The footprint's half-length and half-width, padding included (costmap_common_params:
  // 0.42 x 0.33 m padded by 0.1 m).
  double half_length = 0.31, half_width = 0.265;
};
// Throws std::invalid_argument naming the first bad parameter.
void validate(const TrajectoryPlannerParams& p);

// One scored rollout.
struct Trajectory {
  double vx = 0.0, vth = 0.0;
  double cost = -1.0;  // < 0: illegal (-1 footprint or off the window, -2 no way to the path or goal)
  Pose end;            // its last legal point (the start if none)
  int points = 0;
};

class TrajectoryPlanner {
 public:
  // Sizes the maps for windows of up to max_nx x max_ny cells and plans of up to max_plan points.
  void reset(const TrajectoryPlannerParams& p, int max_nx, int max_ny, std::size_t max_plan);
  // The global plan as the window will use it (already cut to the window's reach), in order.
  void set_plan(const Vec2* pts, std::size_t n);
  // The path and goal maps on window w for a robot at q (call before score / find_best).
  void compute_maps(const CostWindow& w, const Pose& q);
  // One rollout's cost (the maps of compute_maps).
  Trajectory score(const CostWindow& w, const Pose& q, double vx, double vth, double vx_samp, double vth_samp) const;
  // The cycle's choice (createTrajectories) and the oscillation / escape bookkeeping; cost < 0:
  // no legal command (the caller stops). An escape that fails only on the footprint is returned
  // with cost 1 (move back even where the map says blocked).
  Trajectory find_best(const CostWindow& w, const Pose& q, double vx, double vth);
  // The footprint's outline cost at a pose: the largest cost of its cells, -1 if one is lethal,
  // -3 if a corner is off the window.
  double footprint_cost(const CostWindow& w, double x, double y, double theta) const;
  int path_dist_at(int ci, int cj) const { return path_[static_cast<std::size_t>(cj) * nx_ + ci]; }
  int goal_dist_at(int ci, int cj) const { return goal_[static_cast<std::size_t>(cj) * nx_ + ci]; }
  int obstacle_costs() const { return nx_ * ny_; }
  bool escaping() const { return escaping_; }
  const TrajectoryPlannerParams& params() const { return p_; }
  void clear_state();  // the oscillation and escape flags (a new goal)

 private:
  void propagate(std::vector<int>& dist, int head, int tail, const CostWindow& w, bool use_robot);
  TrajectoryPlannerParams p_;
  int nx_ = 0, ny_ = 0;
  std::vector<int> path_, goal_, queue_;
  std::vector<std::uint8_t> mark_, within_robot_;
  std::vector<Vec2> plan_, adjusted_;
  bool have_goal_ = false;
  // Oscillation and escape state (trajectory_planner.cpp's flags).
  bool rotating_left_ = false, rotating_right_ = false, stuck_left_ = false, stuck_right_ = false;
  bool escaping_ = false;
  double prev_x_ = 0.0, prev_y_ = 0.0, escape_x_ = 0.0, escape_y_ = 0.0, escape_theta_ = 0.0;
};

}  // namespace iaofc::sim
