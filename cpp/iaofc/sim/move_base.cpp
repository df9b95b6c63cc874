#include "iaofc/sim/move_base.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "iaofc/core/number_text.hpp"
#include "iaofc/core/pi.hpp"
#include "iaofc/sim/map.hpp"

namespace iaofc::sim {
namespace {
using core::kPi;
void require(bool ok, const char* name, double v, const char* what) {
  if (!ok) throw std::invalid_argument(std::string(name) + ": must be " + what + ", got " + core::number_text(v));
}
}  // namespace

MoveBase::MoveBase(MoveBaseParams p) : p_(p) {
  validate(p.local);
  require(std::isfinite(p.resolution) && p.resolution > 0, "resolution", p.resolution, "> 0");
  require(std::isfinite(p.obstacle_range) && p.obstacle_range > 0, "obstacle_range", p.obstacle_range, "> 0");
  require(std::isfinite(p.raytrace_range) && p.raytrace_range > 0, "raytrace_range", p.raytrace_range, "> 0");
  require(std::isfinite(p.inflation_radius) && p.inflation_radius >= 0, "inflation_radius", p.inflation_radius,
          ">= 0");
  require(std::isfinite(p.cost_scaling_factor) && p.cost_scaling_factor >= 0, "cost_scaling_factor",
          p.cost_scaling_factor, ">= 0");
  require(std::isfinite(p.local_window) && p.local_window >= 4 * p.resolution, "local_window", p.local_window,
          ">= 4 resolution");
  require(p.planner_frequency > 0, "planner_frequency", p.planner_frequency, "> 0 (inf: every cycle)");
  require(p.controller_patience >= 0, "controller_patience", p.controller_patience, ">= 0");
  require(p.planner_patience >= 0, "planner_patience", p.planner_patience, ">= 0");
  require(std::isfinite(p.conservative_reset_dist) && p.conservative_reset_dist >= 0, "conservative_reset_dist",
          p.conservative_reset_dist, ">= 0");
  require(std::isfinite(p.aggressive_reset_dist) && p.aggressive_reset_dist >= 0, "aggressive_reset_dist",
          p.aggressive_reset_dist, ">= 0");
  require(std::isfinite(p.rotate_sim_granularity) && p.rotate_sim_granularity >= 1e-3, "rotate_sim_granularity",
          p.rotate_sim_granularity, ">= 0.001");
  require(std::isfinite(p.rotate_tolerance) && p.rotate_tolerance > 0, "rotate_tolerance", p.rotate_tolerance,
          "> 0");
}

void MoveBase::reset(const EpisodeContext& ctx) {
  if (!ctx.map) throw std::invalid_argument("move_base: needs the episode's map (its bounds)");
  if (ctx.scan_beams <= 0) throw std::invalid_argument("move_base: needs a scan: sensor='laser' or another scan sensor");
  ctx_ = ctx;
  CostmapOptions o;
  o.resolution = p_.resolution;
  o.obstacle_range = p_.obstacle_range;
  o.raytrace_range = p_.raytrace_range;
  // costmap_2d inflates for the padded footprint: its inscribed radius is the nearer edge.
  o.inscribed_radius = std::min(p_.local.half_length, p_.local.half_width);
  o.inflation_radius = p_.inflation_radius;
  o.cost_scaling_factor = p_.cost_scaling_factor;
  costmap_.reset(ctx.map->width, ctx.map->height, o);
  planner_.reset(costmap_.nx(), costmap_.ny());
  const int side = static_cast<int>(std::lround(p_.local_window / p_.resolution));
  const std::size_t cells = static_cast<std::size_t>(costmap_.nx()) * static_cast<std::size_t>(costmap_.ny());
  TrajectoryPlannerParams lp = p_.local;
  local_.reset(lp, std::min(side, costmap_.nx()), std::min(side, costmap_.ny()), cells + 2);
  plan_.clear();
  plan_.reserve(cells + 2);
  cut_.clear();
  cut_.reserve(cells + 2);
  plan_start_ = 0;
  state_ = State::Planning;
  trigger_ = Trigger::Planning;
  recovery_index_ = recoveries_run_ = 0;
  last_valid_plan_ = last_valid_control_ = next_plan_ = 0.0;
  have_plan_ = rotating_ = got_180_ = false;
  start_angle_ = 0.0;
  have_prev_ = false;
}

CostWindow MoveBase::window(Vec2 pos) const {
  const int side = static_cast<int>(std::lround(p_.local_window / p_.resolution));
  const int c = costmap_.clamped_cell_of(pos);
  const int nx = costmap_.nx(), ny = costmap_.ny();
  CostWindow w;
  w.cost = costmap_.costs();
  w.stride = nx;
  w.res = costmap_.resolution();
  w.nx = std::min(side, nx);
  w.ny = std::min(side, ny);
  w.i0 = std::clamp(c % nx - side / 2, 0, nx - w.nx);
  w.j0 = std::clamp(c / nx - side / 2, 0, ny - w.ny);
  return w;
}

bool MoveBase::make_plan(Vec2 pos) {
  const int start = costmap_.clamped_cell_of(pos), goal = costmap_.clamped_cell_of(ctx_.goal);
  if (!planner_.plan(costmap_.costs(), start, goal)) return false;
  const std::vector<int>& c = planner_.cells();
  plan_.clear();
  plan_.push_back(pos);
  for (std::size_t k = 1; k + 1 < c.size(); ++k) plan_.push_back(costmap_.center(c[k]));
  plan_.push_back(ctx_.goal);
  plan_start_ = 0;
  have_plan_ = true;
  return true;
}

bool MoveBase::recover(const Observation& obs, Command& out) {
  out = Command{0.0, 0.0};
  const int n = p_.clearing_rotation_allowed ? 4 : 2;
  if (!p_.recovery_behavior_enabled || recovery_index_ >= n) {
    state_ = State::Aborted;  // move_base aborts the goal: the robot stays where it is
    return true;
  }
  const Vec2 pos{obs.pose.x, obs.pose.y};
  const bool rotate = p_.clearing_rotation_allowed && (recovery_index_ == 1 || recovery_index_ == 3);
  if (!rotate) {
    ++recoveries_run_;
    const double side = recovery_index_ == 0 ? p_.conservative_reset_dist : p_.aggressive_reset_dist;
    if (p_.reset_clears) costmap_.clear_outside(pos, side);
    return true;
  }
  // RotateRecovery, one cycle of its loop.
  const double theta = obs.pose.theta;
  if (!rotating_) {
    ++recoveries_run_;
    rotating_ = true;
    got_180_ = false;
    start_angle_ = theta;
  }
  if (got_180_ && std::abs(wrap_angle(start_angle_ - theta)) <= p_.rotate_tolerance) {
    rotating_ = false;
    return true;
  }
  double dist_left;
  if (!got_180_) {
    const double to_180 = std::abs(wrap_angle(start_angle_ + kPi - theta));
    dist_left = kPi + to_180;
    if (to_180 < p_.rotate_tolerance) got_180_ = true;
  } else {
    dist_left = std::abs(wrap_angle(start_angle_ - theta));
  }
  const CostWindow w = window(pos);
  for (double a = 0.0; a < dist_left; a += p_.rotate_sim_granularity) {
    if (local_.footprint_cost(w, pos.x, pos.y, theta + a) < 0.0) {
      rotating_ = false;  // a potential collision: the behaviour gives up
      return true;
    }
  }
  const TrajectoryPlannerParams& lp = p_.local;
  out.omega = std::clamp(std::sqrt(2.0 * lp.acc_lim_theta * dist_left), lp.min_in_place_vel_theta, lp.max_vel_theta);
  return false;
}

Command MoveBase::command(const Observation& obs) {
  const double dt = ctx_.robot.dt;
  const double t = obs.step * dt;
  const Vec2 pos{obs.pose.x, obs.pose.y};
  // Odometry: the motion over the last period.
  double vx = 0.0, vth = 0.0;
  if (have_prev_) {
    const double dth = wrap_angle(obs.pose.theta - prev_pose_.theta);
    const double mid = prev_pose_.theta + 0.5 * dth;
    vx = ((obs.pose.x - prev_pose_.x) * std::cos(mid) + (obs.pose.y - prev_pose_.y) * std::sin(mid)) / dt;
    vth = dth / dt;
  }
  prev_pose_ = obs.pose;
  have_prev_ = true;
  if (obs.scan) costmap_.update(obs.scan->origin, obs.scan->points.data(), obs.scan->points.size());
  Command out{0.0, 0.0};
  if (state_ == State::Aborted) return out;
  if (state_ == State::Clearing) {
    if (recover(obs, out) && state_ != State::Aborted) {
      ++recovery_index_;
      state_ = State::Planning;
      last_valid_plan_ = t;
    }
    return out;
  }
  // The global planner (its own thread in move_base, at planner_frequency).
  if (t + 1e-9 >= next_plan_) {
    if (std::isfinite(p_.planner_frequency))
      while (next_plan_ <= t + 1e-9) next_plan_ += 1.0 / p_.planner_frequency;
    if (make_plan(pos)) {
      last_valid_plan_ = t;
      if (trigger_ == Trigger::Planning) recovery_index_ = 0;
      if (state_ == State::Planning) state_ = State::Controlling;
    } else if (state_ == State::Planning && t > last_valid_plan_ + p_.planner_patience) {
      state_ = State::Clearing;
      trigger_ = Trigger::Planning;
      return out;
    }
  }
  if (state_ != State::Controlling) return out;
  // TrajectoryPlannerROS: prune the plan to the points from the first within 1 m of the robot,
  // then keep its part within half the window (and the first point beyond).
  const double half = 0.5 * p_.local_window;
  while (plan_start_ < plan_.size() && norm(plan_[plan_start_] - pos) >= 1.0) ++plan_start_;
  cut_.clear();
  for (std::size_t k = plan_start_; k < plan_.size(); ++k) {
    cut_.push_back(plan_[k]);
    if (norm(plan_[k] - pos) > half) break;
  }
  bool valid = false;
  if (!cut_.empty()) {
    const CostWindow w = window(pos);
    local_.set_plan(cut_.data(), cut_.size());
    local_.compute_maps(w, obs.pose);
    const Trajectory best = local_.find_best(w, obs.pose, vx, vth);
    if (best.cost >= 0) {
      valid = true;
      out.v = best.vx;
      out.omega = best.vth;
    }
  }
  if (valid) {
    last_valid_control_ = t;
    if (trigger_ == Trigger::Controlling) recovery_index_ = 0;
    return out;
  }
  out = Command{0.0, 0.0};
  if (t > last_valid_control_ + p_.controller_patience) {
    state_ = State::Clearing;
    trigger_ = Trigger::Controlling;
  } else {
    state_ = State::Planning;
    last_valid_plan_ = t;
  }
  return out;
}

std::unique_ptr<Controller> MoveBase::clone() const { return std::make_unique<MoveBase>(*this); }

}  // namespace iaofc::sim
