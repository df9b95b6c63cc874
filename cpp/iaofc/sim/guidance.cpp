#include "iaofc/sim/guidance.hpp"

#include <algorithm>
#include <ctime>
#include <stdexcept>

#include "iaofc/core/number_text.hpp"

namespace iaofc::sim {

GuidancePath::GuidancePath(Polygon pts) : points(std::move(pts)) {
  s.resize(points.size(), 0.0);
  for (std::size_t i = 1; i < points.size(); ++i) s[i] = s[i - 1] + norm(points[i] - points[i - 1]);
  length = s.empty() ? 0.0 : s.back();
}

void GuidancePath::assign(const Vec2* pts, std::size_t n) {
  points.assign(pts, pts + n);
  s.resize(n);
  if (n) s[0] = 0.0;
  for (std::size_t i = 1; i < n; ++i) s[i] = s[i - 1] + norm(points[i] - points[i - 1]);
  length = n ? s.back() : 0.0;
}

Vec2 GuidancePath::at(double arc) const {
  if (points.empty()) return {};
  if (!(arc > 0)) return points.front();
  if (arc >= length) return points.back();
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(s.begin(), s.end(), arc) - s.begin()) - 1;
  const double seg = s[i + 1] - s[i];
  const double f = seg > 0 ? (arc - s[i]) / seg : 0.0;
  return points[i] + f * (points[i + 1] - points[i]);
}

Vec2 PathFollower::update(Vec2 pos, double lookahead) {
  const GuidancePath& p = *path_;
  if (p.points.size() < 2) return p.points.empty() ? pos : p.points.back();
  const double window = progress_ + 2.0 * lookahead;
  double best_d = HUGE_VAL, best_s = progress_;
  std::size_t best_seg = seg_;
  for (std::size_t i = seg_; i + 1 < p.points.size() && p.s[i] <= window; ++i) {
    const Vec2 a = p.points[i], e = p.points[i + 1] - a;
    const double l2 = dot(e, e);
    const double f = l2 > 0 ? std::clamp(dot(pos - a, e) / l2, 0.0, 1.0) : 0.0;
    const double arc = std::min(p.s[i] + f * (p.s[i + 1] - p.s[i]), window);
    const double d = norm(pos - p.at(arc));
    if (d < best_d) {
      best_d = d;
      best_s = arc;
      best_seg = i;
    }
  }
  if (best_s > progress_) {
    progress_ = best_s;
    seg_ = best_seg;
  }
  return p.at(progress_ + lookahead);
}

double PathFollower::remaining_fraction() const {
  if (!path_ || !(path_->length > 0)) return 0.0;
  return std::clamp((path_->length - progress_) / path_->length, 0.0, 1.0);
}

double profile_clock() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void CostmapGuidance::reset(double width, double height, Vec2 goal, const GuidanceOptions& g, double dt,
                            bool profile) {
  if (!(g.replan_hz > 0))  // NaN too
    throw std::invalid_argument("replan_hz: must be > 0 (inf: every control step), got " +
                                core::number_text(g.replan_hz));
  CostmapOptions o;
  o.resolution = g.resolution;
  o.obstacle_range = g.obstacle_range;
  o.raytrace_range = g.raytrace_range;
  o.inscribed_radius = g.inscribed_radius;
  o.inflation_radius = g.inflation_radius;
  o.cost_scaling_factor = g.cost_scaling_factor;
  costmap_.reset(width, height, o);
  planner_.reset(costmap_.nx(), costmap_.ny());
  const std::size_t n = static_cast<std::size_t>(costmap_.nx()) * static_cast<std::size_t>(costmap_.ny());
  // A path visits each cell at most once, plus the robot's position and the goal.
  if (buf_.capacity() < n + 2) {
    buf_.reserve(n + 2);
    cells_.reserve(n);
    cell_costs_.reserve(n);
    path_.reserve(n + 2);
  }
  buf_.clear();
  cells_.clear();
  cell_costs_.clear();
  path_.assign(nullptr, 0);
  follower_.reset(&path_);
  goal_ = goal;
  lookahead_ = g.lookahead;
  interval_ = std::isinf(g.replan_hz) ? 0.0 : 1.0 / g.replan_hz;
  dt_ = dt;
  next_time_ = 0.0;
  first_length_ = 0.0;
  have_path_ = false;
  profile_ = profile;
  stats_ = GuidanceStats{};
}

bool CostmapGuidance::replan(Vec2 pos) {
  ++stats_.plans;
  const int start = costmap_.clamped_cell_of(pos), goal = costmap_.clamped_cell_of(goal_);
  const bool ok = planner_.plan(costmap_.costs(), start, goal);
  stats_.expanded += planner_.expanded();
  if (!ok) {
    ++stats_.failed_plans;
    return false;
  }
  const std::vector<int>& c = planner_.cells();
  cells_.assign(c.begin(), c.end());
  cell_costs_.resize(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) cell_costs_[k] = costmap_.costs()[c[k]];
  buf_.clear();
  buf_.push_back(pos);
  for (std::size_t k = 1; k + 1 < c.size(); ++k) buf_.push_back(costmap_.center(c[k]));
  buf_.push_back(goal_);
  path_.assign(buf_.data(), buf_.size());
  follower_.reset(&path_);
  if (!have_path_) first_length_ = path_.length;
  have_path_ = true;
  return true;
}

bool CostmapGuidance::path_blocked() const {
  const std::uint8_t* cost = costmap_.costs();
  // The rest of the path: cells_[k] is the cell of the path's point k.
  for (std::size_t k = follower_.segment(); k < cells_.size(); ++k)
    if (cost[cells_[k]] >= kCostInscribed && cell_costs_[k] < kCostInscribed) return true;
  return false;
}

Vec2 CostmapGuidance::update(Vec2 origin, const Vec2* hits, std::size_t n, Vec2 pos, int step) {
  const double t0 = profile_ ? profile_clock() : 0.0;
  costmap_.update(origin, hits, n);
  const double t1 = profile_ ? profile_clock() : 0.0;
  if (profile_) stats_.costmap_time += t1 - t0;
  const double t = step * dt_;
  bool due = !have_path_ || t + 1e-9 >= next_time_;
  if (due) {
    // The next scheduled plan: the first multiple of the interval after now.
    if (interval_ > 0)
      while (next_time_ <= t + 1e-9) next_time_ += interval_;
  } else if (costmap_.last_added() > 0 && path_blocked()) {
    due = true;
    ++stats_.triggered_plans;
  }
  if (due) {
    replan(pos);
    if (profile_) stats_.planning_time += profile_clock() - t1;
  }
  if (!have_path_) return goal_;
  return follower_.update(pos, lookahead_);
}

double CostmapGuidance::remaining_fraction() const {
  if (!have_path_ || !(first_length_ > 0)) return 1.0;
  return std::clamp((path_.length - follower_.progress()) / first_length_, 0.0, 1.0);
}

}  // namespace iaofc::sim
