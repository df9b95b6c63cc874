#include "iaofc/sim/trajectory_planner.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <stdexcept>
#include <string>

#include "iaofc/core/number_text.hpp"
#include "iaofc/sim/costmap.hpp"

namespace iaofc::sim {
namespace {
void require(bool ok, const char* name, double v, const char* what) {
  if (!ok) throw std::invalid_argument(std::string(name) + ": must be " + what + ", got " + core::number_text(v));
}
// The velocity after one rollout step: towards the sample by at most acc * dt.
double towards(double target, double v, double acc, double dt) {
  return target >= v ? std::min(target, v + acc * dt) : std::max(target, v - acc * dt);
}
}  // namespace

bool CostWindow::cell(double x, double y, int& ci, int& cj) const {
  const double fx = std::floor(x / res) - i0, fy = std::floor(y / res) - j0;
  if (!(fx >= 0 && fx < nx && fy >= 0 && fy < ny)) return false;
  ci = static_cast<int>(fx);
  cj = static_cast<int>(fy);
  return true;
}

void validate(const TrajectoryPlannerParams& p) {
  require(std::isfinite(p.max_vel_x) && p.max_vel_x > 0, "max_vel_x", p.max_vel_x, "> 0");
  require(std::isfinite(p.min_vel_x) && p.min_vel_x >= 0 && p.min_vel_x <= p.max_vel_x, "min_vel_x", p.min_vel_x,
          "in [0, max_vel_x]");
  require(std::isfinite(p.max_vel_theta) && p.max_vel_theta > 0, "max_vel_theta", p.max_vel_theta, "> 0");
  require(std::isfinite(p.min_vel_theta) && p.min_vel_theta < 0, "min_vel_theta", p.min_vel_theta, "< 0");
  require(std::isfinite(p.min_in_place_vel_theta) && p.min_in_place_vel_theta >= 0, "min_in_place_vel_theta",
          p.min_in_place_vel_theta, ">= 0");
  require(std::isfinite(p.acc_lim_x) && p.acc_lim_x > 0, "acc_lim_x", p.acc_lim_x, "> 0");
  require(std::isfinite(p.acc_lim_theta) && p.acc_lim_theta > 0, "acc_lim_theta", p.acc_lim_theta, "> 0");
  require(std::isfinite(p.escape_vel) && p.escape_vel < 0, "escape_vel", p.escape_vel, "< 0");
  require(std::isfinite(p.sim_time) && p.sim_time > 0 && p.sim_time <= 20, "sim_time", p.sim_time, "in (0, 20]");
  require(std::isfinite(p.sim_granularity) && p.sim_granularity >= 1e-3, "sim_granularity", p.sim_granularity,
          ">= 0.001");
  require(std::isfinite(p.angular_sim_granularity) && p.angular_sim_granularity >= 1e-3, "angular_sim_granularity",
          p.angular_sim_granularity, ">= 0.001");
  require(p.vx_samples >= 2 && p.vx_samples <= 100, "vx_samples", p.vx_samples, "in [2, 100]");
  require(p.vtheta_samples >= 2 && p.vtheta_samples <= 200, "vtheta_samples", p.vtheta_samples, "in [2, 200]");
  require(std::isfinite(p.sim_period) && p.sim_period > 0, "sim_period", p.sim_period, "> 0");
  require(std::isfinite(p.pdist_scale) && p.pdist_scale >= 0, "pdist_scale", p.pdist_scale, ">= 0");
  require(std::isfinite(p.gdist_scale) && p.gdist_scale >= 0, "gdist_scale", p.gdist_scale, ">= 0");
  require(std::isfinite(p.occdist_scale) && p.occdist_scale >= 0, "occdist_scale", p.occdist_scale, ">= 0");
  require(std::isfinite(p.heading_lookahead), "heading_lookahead", p.heading_lookahead, "finite");
  require(std::isfinite(p.oscillation_reset_dist) && p.oscillation_reset_dist >= 0, "oscillation_reset_dist",
          p.oscillation_reset_dist, ">= 0");
  require(std::isfinite(p.escape_reset_dist) && p.escape_reset_dist >= 0, "escape_reset_dist", p.escape_reset_dist,
          ">= 0");
  require(std::isfinite(p.escape_reset_theta) && p.escape_reset_theta >= 0, "escape_reset_theta",
          p.escape_reset_theta, ">= 0");
  require(std::isfinite(p.half_length) && p.half_length > 0, "half_length", p.half_length, "> 0");
  require(std::isfinite(p.half_width) && p.half_width > 0, "half_width", p.half_width, "> 0");
}

void TrajectoryPlanner::reset(const TrajectoryPlannerParams& p, int max_nx, int max_ny, std::size_t max_plan) {
  validate(p);
  p_ = p;
  const std::size_t n = static_cast<std::size_t>(max_nx) * static_cast<std::size_t>(max_ny);
  path_.assign(n, 0);
  goal_.assign(n, 0);
  mark_.assign(n, 0);
  within_robot_.assign(n, 0);
  // A plan point between two of the planner's cells adds at most one point at the resolution
  // (the cells are neighbours, at most sqrt 2 cells apart): twice the points, and the queue
  // holds each cell once plus the plan's points.
  plan_.clear();
  plan_.reserve(max_plan);
  adjusted_.clear();
  adjusted_.reserve(2 * max_plan + 2);
  queue_.assign(n + 2 * max_plan + 2, 0);
  nx_ = ny_ = 0;
  have_goal_ = false;
  clear_state();
}

void TrajectoryPlanner::clear_state() {
  rotating_left_ = rotating_right_ = stuck_left_ = stuck_right_ = escaping_ = false;
  prev_x_ = prev_y_ = escape_x_ = escape_y_ = escape_theta_ = 0.0;
}

void TrajectoryPlanner::set_plan(const Vec2* pts, std::size_t n) {
  n = std::min(n, plan_.capacity());
  plan_.assign(pts, pts + n);
}

void TrajectoryPlanner::propagate(std::vector<int>& dist, int head, int tail, const CostWindow& w, bool use_robot) {
  const int obstacle = nx_ * ny_;
  while (head < tail) {
    const int c = queue_[static_cast<std::size_t>(head++)];
    const int ci = c % nx_, cj = c / nx_;
    const int nb[4] = {ci > 0 ? c - 1 : -1, ci < nx_ - 1 ? c + 1 : -1, cj > 0 ? c - nx_ : -1,
                       cj < ny_ - 1 ? c + nx_ : -1};
    for (const int k : nb) {
      if (k < 0 || mark_[static_cast<std::size_t>(k)]) continue;
      mark_[static_cast<std::size_t>(k)] = 1;
      const std::uint8_t cost = w.at(k % nx_, k / nx_);
      if (!(use_robot && within_robot_[static_cast<std::size_t>(k)]) && cost >= kCostInscribed) {
        dist[static_cast<std::size_t>(k)] = obstacle;
        continue;
      }
      const int d = dist[static_cast<std::size_t>(c)] + 1;
      if (d < dist[static_cast<std::size_t>(k)]) dist[static_cast<std::size_t>(k)] = d;
      queue_[static_cast<std::size_t>(tail++)] = k;
    }
  }
}

void TrajectoryPlanner::compute_maps(const CostWindow& w, const Pose& q) {
  nx_ = w.nx;
  ny_ = w.ny;
  const std::size_t n = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  if (n > path_.size()) throw std::invalid_argument("TrajectoryPlanner: the window is larger than reset() sized");
  const int unreachable = nx_ * ny_ + 1;
  std::fill_n(path_.begin(), n, unreachable);
  std::fill_n(goal_.begin(), n, unreachable);
  std::fill_n(within_robot_.begin(), n, std::uint8_t{0});
  // The cells whose centres lie under the robot's (padded) footprint.
  const double c = std::cos(q.theta), s = std::sin(q.theta);
  const double reach = std::hypot(p_.half_length, p_.half_width);
  int lo_i, lo_j, hi_i, hi_j;
  const double res = w.res;
  lo_i = std::max(0, static_cast<int>(std::floor((q.x - reach) / res)) - w.i0);
  lo_j = std::max(0, static_cast<int>(std::floor((q.y - reach) / res)) - w.j0);
  hi_i = std::min(nx_ - 1, static_cast<int>(std::floor((q.x + reach) / res)) - w.i0);
  hi_j = std::min(ny_ - 1, static_cast<int>(std::floor((q.y + reach) / res)) - w.j0);
  for (int j = lo_j; j <= hi_j; ++j)
    for (int i = lo_i; i <= hi_i; ++i) {
      const double dx = (i + w.i0 + 0.5) * res - q.x, dy = (j + w.j0 + 0.5) * res - q.y;
      const double fx = c * dx + s * dy, fy = -s * dx + c * dy;
      if (std::abs(fx) <= p_.half_length && std::abs(fy) <= p_.half_width)
        within_robot_[static_cast<std::size_t>(j) * nx_ + i] = 1;
    }
  // The plan at the map's resolution (points added between any two farther apart than a cell).
  adjusted_.clear();
  if (!plan_.empty()) {
    adjusted_.push_back(plan_[0]);
    for (std::size_t k = 1; k < plan_.size(); ++k) {
      const Vec2 a = plan_[k - 1], b = plan_[k];
      const double d2 = (b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y);
      if (d2 > res * res) {
        const int steps = static_cast<int>(std::ceil(std::sqrt(d2) / res));
        for (int m = 1; m < steps && adjusted_.size() + 2 < adjusted_.capacity(); ++m)
          adjusted_.push_back({a.x + m * (b.x - a.x) / steps, a.y + m * (b.y - a.y) / steps});
      }
      if (adjusted_.size() < adjusted_.capacity()) adjusted_.push_back(b);
    }
  }
  // Path map: every plan point in the window until the plan first leaves it.
  std::fill_n(mark_.begin(), n, std::uint8_t{0});
  int tail = 0;
  bool started = false;
  for (const Vec2& p : adjusted_) {
    int ci, cj;
    if (w.cell(p.x, p.y, ci, cj)) {
      const int k = cj * nx_ + ci;
      path_[static_cast<std::size_t>(k)] = 0;
      mark_[static_cast<std::size_t>(k)] = 1;
      queue_[static_cast<std::size_t>(tail++)] = k;
      started = true;
    } else if (started) {
      break;
    }
  }
  propagate(path_, 0, tail, w, true);
  // Goal map: from the last plan point in the window (before the plan first leaves it).
  std::fill_n(mark_.begin(), n, std::uint8_t{0});
  int goal_cell = -1;
  for (const Vec2& p : adjusted_) {
    int ci, cj;
    if (w.cell(p.x, p.y, ci, cj)) goal_cell = cj * nx_ + ci;
    else if (goal_cell >= 0) break;
  }
  have_goal_ = goal_cell >= 0;
  if (have_goal_) {
    goal_[static_cast<std::size_t>(goal_cell)] = 0;
    mark_[static_cast<std::size_t>(goal_cell)] = 1;
    queue_[0] = goal_cell;
    propagate(goal_, 0, 1, w, false);
  }
}

double TrajectoryPlanner::footprint_cost(const CostWindow& w, double x, double y, double theta) const {
  int ci, cj;
  if (!w.cell(x, y, ci, cj)) return -3.0;
  const double c = std::cos(theta), s = std::sin(theta);
  const double L = p_.half_length, W = p_.half_width;
  // costmap_common_params' order: (-l, -w), (-l, w), (l, w), (l, -w), padded outwards.
  const double fx[4] = {-L, -L, L, L}, fy[4] = {-W, W, W, -W};
  int cx[4], cy[4];
  for (int k = 0; k < 4; ++k)
    if (!w.cell(x + fx[k] * c - fy[k] * s, y + fx[k] * s + fy[k] * c, cx[k], cy[k])) return -3.0;
  double best = 0.0;
  for (int k = 0; k < 4; ++k) {
    // costmap_2d's LineIterator: Bresenham from corner k to corner k + 1, both ends.
    int x0 = cx[k], y0 = cy[k];
    const int x1 = cx[(k + 1) & 3], y1 = cy[(k + 1) & 3];
    const int dx = std::abs(x1 - x0), dy = std::abs(y1 - y0);
    const int sx = x1 >= x0 ? 1 : -1, sy = y1 >= y0 ? 1 : -1;
    int xinc1 = sx, xinc2 = sx, yinc1 = sy, yinc2 = sy, den, num, numadd, npix;
    if (dx >= dy) {
      xinc1 = 0;
      yinc2 = 0;
      den = dx;
      num = dx / 2;
      numadd = dy;
      npix = dx;
    } else {
      xinc2 = 0;
      yinc1 = 0;
      den = dy;
      num = dy / 2;
      numadd = dx;
      npix = dy;
    }
    for (int p = 0; p <= npix; ++p) {
      const std::uint8_t cost = w.at(x0, y0);
      if (cost == kCostLethal) return -1.0;
      if (cost > best) best = cost;
      num += numadd;
      if (num >= den) {
        num -= den;
        x0 += xinc1;
        y0 += yinc1;
      }
      x0 += xinc2;
      y0 += yinc2;
    }
  }
  return best;
}

Trajectory TrajectoryPlanner::score(const CostWindow& w, const Pose& q, double vx, double vth, double vx_samp,
                                    double vth_samp) const {
  Trajectory t;
  t.vx = vx_samp;
  t.vth = vth_samp;
  t.end = q;
  int steps = static_cast<int>(std::max(std::abs(vx_samp) * p_.sim_time / p_.sim_granularity,
                                        std::abs(vth_samp) / p_.angular_sim_granularity) +
                               0.5);
  if (steps == 0) steps = 1;
  const double dt = p_.sim_time / steps;
  const int impossible = obstacle_costs();
  double x = q.x, y = q.y, th = q.theta, v = vx, w_ = vth;
  double path_dist = 0.0, goal_dist = 0.0, occ = 0.0;
  for (int i = 0; i < steps; ++i) {
    int ci, cj;
    if (!w.cell(x, y, ci, cj)) return t;  // cost -1
    const double fc = footprint_cost(w, x, y, th);
    if (fc < 0) return t;
    occ = std::max({occ, fc, static_cast<double>(w.at(ci, cj))});
    path_dist = path_dist_at(ci, cj);
    goal_dist = goal_dist_at(ci, cj);
    if (impossible <= goal_dist || impossible <= path_dist) {
      t.cost = -2.0;
      return t;
    }
    t.end = Pose{x, y, th};
    ++t.points;
    v = towards(vx_samp, v, p_.acc_lim_x, dt);
    w_ = towards(vth_samp, w_, p_.acc_lim_theta, dt);
    x += v * std::cos(th) * dt;
    y += v * std::sin(th) * dt;
    th += w_ * dt;
  }
  const double k = p_.meter_scoring ? w.res : 1.0;
  t.cost = p_.pdist_scale * k * path_dist + p_.gdist_scale * k * goal_dist + p_.occdist_scale * occ;
  return t;
}

Trajectory TrajectoryPlanner::find_best(const CostWindow& w, const Pose& q, double vx, double vth) {
  const TrajectoryPlannerParams& p = p_;
  double max_vx = std::max(std::min(p.max_vel_x, vx + p.acc_lim_x * p.sim_period), p.min_vel_x);
  const double min_vx = std::max(p.min_vel_x, vx - p.acc_lim_x * p.sim_period);
  const double max_vth = std::min(p.max_vel_theta, vth + p.acc_lim_theta * p.sim_period);
  const double min_vth = std::max(p.min_vel_theta, vth - p.acc_lim_theta * p.sim_period);
  const double dvx = (max_vx - min_vx) / (p.vx_samples - 1);
  const double dvth = (max_vth - min_vth) / (p.vtheta_samples - 1);
  Trajectory best;
  best.cost = -1.0;
  auto better = [&](const Trajectory& c) { return c.cost >= 0 && (c.cost < best.cost || best.cost < 0); };
  if (!escaping_) {
    double vx_s = min_vx;
    for (int i = 0; i < p.vx_samples; ++i) {
      Trajectory c = score(w, q, vx, vth, vx_s, 0.0);
      if (better(c)) best = c;
      double vth_s = min_vth;
      for (int j = 0; j < p.vtheta_samples - 1; ++j) {
        c = score(w, q, vx, vth, vx_s, vth_s);
        if (better(c)) best = c;
        vth_s += dvth;
      }
      vx_s += dvx;
    }
  }
  // In-place rotations: the one whose look-ahead point is nearest the local goal.
  double heading_dist = DBL_MAX;
  double vth_s = min_vth;
  for (int i = 0; i < p.vtheta_samples; ++i) {
    const double limited =
        vth_s > 0 ? std::max(vth_s, p.min_in_place_vel_theta) : std::min(vth_s, -p.min_in_place_vel_theta);
    const Trajectory c = score(w, q, vx, vth, 0.0, limited);
    if (c.cost >= 0 && (c.cost <= best.cost || best.cost < 0) && (vth_s > dvth || vth_s < -dvth)) {
      const double xr = c.end.x + p.heading_lookahead * std::cos(c.end.theta);
      const double yr = c.end.y + p.heading_lookahead * std::sin(c.end.theta);
      int ci, cj;
      if (w.cell(xr, yr, ci, cj)) {
        const double ahead = goal_dist_at(ci, cj);
        if (ahead < heading_dist) {
          if ((vth_s < 0 && !stuck_left_) || (vth_s > 0 && !stuck_right_)) {
            best = c;
            heading_dist = ahead;
          }
        }
      }
    }
    vth_s += dvth;
  }
  auto reset_oscillation = [&] {
    if (std::hypot(q.x - prev_x_, q.y - prev_y_) > p.oscillation_reset_dist)
      rotating_left_ = rotating_right_ = stuck_left_ = stuck_right_ = false;
  };
  auto end_escape = [&] {
    if (std::hypot(q.x - escape_x_, q.y - escape_y_) > p.escape_reset_dist ||
        std::abs(wrap_angle(q.theta - escape_theta_)) > p.escape_reset_theta)
      escaping_ = false;
  };
  if (best.cost >= 0) {
    if (!(best.vx > 0)) {
      // trajectory_planner.cpp: a right turn (vth < 0) sets rotating_left, and stuck_right if the
      // robot was already rotating right since it last moved (and vice versa).
      if (best.vth < 0) {
        if (rotating_right_) stuck_right_ = true;
        rotating_left_ = true;
      } else if (best.vth > 0) {
        if (rotating_left_) stuck_left_ = true;
        rotating_right_ = true;
      }
      prev_x_ = q.x;
      prev_y_ = q.y;
    }
    reset_oscillation();
    end_escape();
    return best;
  }
  // Nothing legal: back up slowly.
  best = score(w, q, vx, vth, p.escape_vel, 0.0);
  reset_oscillation();
  if (!escaping_ && best.cost > -2.0) {
    escape_x_ = q.x;
    escape_y_ = q.y;
    escape_theta_ = q.theta;
    escaping_ = true;
  }
  end_escape();
  if (best.cost == -1.0) best.cost = 1.0;
  return best;
}

}  // namespace iaofc::sim
