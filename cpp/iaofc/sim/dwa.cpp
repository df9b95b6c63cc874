#include "iaofc/sim/dwa.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "iaofc/core/number_text.hpp"
#include "iaofc/core/pi.hpp"

namespace iaofc::sim {
using core::number_text;
namespace {
using core::kPi;
// The smallest squared distance from (x, y) to the points (inf if none). Four running minima
// so that the loop pipelines and vectorises; a minimum does not depend on the order (squared
// distances are never NaN or -0), so the result is the one a single running minimum gives.
double nearest_d2(const Vec2* p, std::size_t n, double x, double y) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double m[4] = {kInf, kInf, kInf, kInf};
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4)
    for (int l = 0; l < 4; ++l) {
      const double dx = p[i + l].x - x, dy = p[i + l].y - y;
      const double d = dx * dx + dy * dy;
      m[l] = d < m[l] ? d : m[l];
    }
  for (; i < n; ++i) {
    const double dx = p[i].x - x, dy = p[i].y - y;
    const double d = dx * dx + dy * dy;
    m[0] = d < m[0] ? d : m[0];
  }
  return std::min(std::min(m[0], m[1]), std::min(m[2], m[3]));
}
void positive(double x, const char* name) {
  if (!(std::isfinite(x) && x > 0)) throw std::invalid_argument(std::string(name) + ": must be > 0, got " + number_text(x));
}
void non_negative(double x, const char* name) {
  if (!(std::isfinite(x) && x >= 0)) throw std::invalid_argument(std::string(name) + ": must be >= 0, got " + number_text(x));
}
}  // namespace

DWA::DWA(DWAParams p) : p_(p), e_(p) {
  if (!std::isnan(p.v_accel)) positive(p.v_accel, "v_accel");
  if (!std::isnan(p.omega_accel)) positive(p.omega_accel, "omega_accel");
  positive(p.horizon, "horizon");
  if (p.v_samples < 2 || p.v_samples > 100) throw std::invalid_argument("v_samples: must be in [2, 100]");
  if (p.omega_samples < 2 || p.omega_samples > 200) throw std::invalid_argument("omega_samples: must be in [2, 200]");
  non_negative(p.heading_weight, "heading_weight");
  non_negative(p.clearance_weight, "clearance_weight");
  non_negative(p.velocity_weight, "velocity_weight");
  if (!std::isnan(p.clearance_cap)) positive(p.clearance_cap, "clearance_cap");
  if (!std::isnan(p.safety_margin)) non_negative(p.safety_margin, "safety_margin");
  if (p.memory_steps < 1 || p.memory_steps > 10000) throw std::invalid_argument("memory_steps: must be in [1, 10000]");
  memory_ = ObstacleMemory(p.memory_steps);  // sized only once validated
}

void DWA::reset(const EpisodeContext& ctx) {
  robot_ = ctx.robot;
  const RobotConfig& r = robot_;
  // Written as ratios of the paper robot's values so that it gets them exactly.
  e_ = p_;
  if (std::isnan(p_.v_accel)) e_.v_accel = std::isfinite(r.v_accel) ? r.v_accel : 60.0 * r.v_max / 30.0;
  if (std::isnan(p_.omega_accel)) e_.omega_accel = std::isfinite(r.omega_accel) ? r.omega_accel : 10.0 * r.omega_max / 2.0;
  if (std::isnan(p_.clearance_cap)) e_.clearance_cap = 40.0 * r.radius / 5.0;
  if (std::isnan(p_.safety_margin)) e_.safety_margin = 3.0 * r.radius / 5.0;
  memory_.clear();
  near_.clear();
  near_.reserve(static_cast<std::size_t>(p_.memory_steps) * kNumRays +
                static_cast<std::size_t>(std::max(0, r.laser.beams)));
}

Command DWA::command(const Observation& obs) {
  const DWAParams& p_ = e_;  // the effective parameters
  // With the laser the current scan's hit points replace the remembered ray hits.
  if (!obs.scan) memory_.add(obs, robot_);
  const double dt = robot_.dt;
  const double v_lo = std::max(0.0, obs.v - p_.v_accel * dt), v_hi = std::min(robot_.v_max, obs.v + p_.v_accel * dt);
  const double w_lo = std::max(-robot_.omega_max, obs.omega - p_.omega_accel * dt);
  const double w_hi = std::min(robot_.omega_max, obs.omega + p_.omega_accel * dt);
  // Rollout steps of dt, but at most kMaxRollout of them (a tiny dt or a long horizon would
  // otherwise make one command take hours): then horizon / kMaxRollout each.
  constexpr double kMaxRollout = 1000;
  const double n_want = std::ceil(p_.horizon / dt);
  const int n_roll = static_cast<int>(std::clamp(n_want, 1.0, kMaxRollout));
  const double roll_dt = n_want > kMaxRollout ? p_.horizon / kMaxRollout : dt;
  // Only remembered points a rollout can come near matter.
  const double reach = v_hi * p_.horizon + robot_.radius + p_.clearance_cap;
  near_.clear();
  const Vec2 here{obs.pose.x, obs.pose.y};
  if (obs.scan) {
    // Every beam's hit point, thinned along the scan to one per quarter radius (neighbouring
    // beams on one obstacle are millimetres apart; the rollouts cost points x samples).
    const double gap2 = 0.0625 * robot_.radius * robot_.radius;
    for (const Vec2& pnt : obs.scan->points) {
      if (norm(pnt - here) > reach) continue;
      if (!near_.empty()) {
        const double dx = pnt.x - near_.back().x, dy = pnt.y - near_.back().y;
        if (dx * dx + dy * dy < gap2) continue;
      }
      near_.push_back(pnt);
    }
  } else {
    for (std::size_t m = 0; m < memory_.size(); ++m)
      if (norm(memory_[m] - here) <= reach) near_.push_back(memory_[m]);
  }
  const double v_move = 0.05 * robot_.v_max;  // standing still is never chosen while moving is safe
  double best = -std::numeric_limits<double>::infinity();
  Command out;
  for (int i = 0; i < p_.v_samples; ++i) {
    const double v = v_lo + (v_hi - v_lo) * i / (p_.v_samples - 1);
    if (v < v_move && v_hi >= v_move) continue;
    for (int j = 0; j < p_.omega_samples; ++j) {
      const double w = w_lo + (w_hi - w_lo) * j / (p_.omega_samples - 1);
      // Roll out the arc: the closest remembered point, and how far the robot gets before
      // coming within the safety margin of one.
      double clear = p_.clearance_cap, free_run = std::numeric_limits<double>::infinity();
      Pose q = obs.pose;
      for (int k = 1; k <= n_roll; ++k) {
        q = integrate_unicycle(obs.pose, v, w, k * roll_dt);
        const double d2 = nearest_d2(near_.data(), near_.size(), q.x, q.y);
        const double c = std::min(p_.clearance_cap, std::sqrt(d2) - robot_.radius);
        clear = std::min(clear, c);
        if (c < p_.safety_margin && !std::isfinite(free_run)) free_run = v * (k - 1) * roll_dt;
      }
      // Admissible: the robot can still brake before the unsafe point.
      if (std::isfinite(free_run) && v > std::sqrt(2.0 * p_.v_accel * free_run)) continue;
      if (std::isfinite(free_run) && free_run <= 0.0) continue;
      const double to_goal = std::atan2(obs.goal.y - q.y, obs.goal.x - q.x);
      const double heading = 1.0 - std::abs(wrap_angle(to_goal - q.theta)) / kPi;
      const double score = p_.heading_weight * heading + p_.clearance_weight * std::max(0.0, clear) / p_.clearance_cap +
                           p_.velocity_weight * v / robot_.v_max;
      if (score > best) {
        best = score;
        out.v = v;
        out.omega = w;
      }
    }
  }
  if (!std::isfinite(best)) {
    // Everything blocked: stop and turn towards the more open side.
    out.v = 0.0;
    out.omega = obs.dleft() >= obs.dright() ? robot_.omega_max : -robot_.omega_max;
  }
  return out;
}

std::unique_ptr<Controller> DWA::clone() const { return std::make_unique<DWA>(*this); }

}  // namespace iaofc::sim
