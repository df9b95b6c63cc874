#include "iaofc/sim/shield.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace iaofc::sim {
namespace {
// Largest motion of any body point between two checked poses of a sweep (map units per robot
// radius): fine enough that a point cannot pass between checks through a margin of this size.
constexpr double kStepFraction = 0.05;
constexpr int kMaxChecks = 200;

void require(bool ok, const char* name, double value, const char* what) {
  if (!ok) throw std::invalid_argument(std::string(name) + ": must be " + what + ", got " + std::to_string(value));
}
}  // namespace

void SafetyShield::configure(const RobotConfig& robot, int scan_beams) {
  require(std::isfinite(robot.shield_horizon) && robot.shield_horizon >= 0 && robot.shield_horizon <= 10,
          "shield_horizon", robot.shield_horizon, "in [0, 10] s (0: off)");
  require(std::isfinite(robot.shield_margin) && robot.shield_margin >= 0, "shield_margin", robot.shield_margin,
          ">= 0");
  require(std::isfinite(robot.shield_reverse) && robot.shield_reverse >= 0, "shield_reverse",
          robot.shield_reverse, ">= 0 (0: never back up)");
  require(std::isfinite(robot.shield_escape) && robot.shield_escape >= 0, "shield_escape", robot.shield_escape,
          ">= 0 (0: back up one period at a time)");
  robot_ = robot;
  horizon_ = robot.shield_horizon;
  if (horizon_ > 0 && scan_beams <= 0)
    throw std::invalid_argument("shield_horizon: the safety shield checks commands against a scan; it needs a "
                                "scan sensor (sensor='laser')");
  margin_ = robot.shield_margin;
  reverse_ = robot.drive.reverse ? std::min(robot.shield_reverse, robot.v_max) : 0.0;
  const double body = robot.footprint.is_disc() ? robot.radius : robot.footprint.circumradius();
  sweep_r_ = body + margin_;
  reach_ = sweep_r_ + robot.v_max * horizon_;
  near_.reserve(static_cast<std::size_t>(std::max(scan_beams, 0)));
  escaping_ = false;
  escape_dist_ = robot.shield_escape;
}

bool SafetyShield::inside(double lx, double ly, double margin) const {
  const Footprint& f = robot_.footprint;
  if (f.is_disc()) {
    const double r = robot_.radius + margin;
    return lx * lx + ly * ly < r * r;
  }
  for (int k = 0; k < f.count; ++k) {
    const BodyBox& b = f.boxes[static_cast<std::size_t>(k)];
    if (std::abs(lx - b.x) < b.half_x + margin && std::abs(ly - b.y) < b.half_y + margin) return true;
  }
  return false;
}

void SafetyShield::gather(const Observation& obs) {
  near_.clear();
  if (!obs.scan) return;
  const double r2 = reach_ * reach_;
  for (const Vec2& p : obs.scan->points) {
    const double dx = p.x - obs.pose.x, dy = p.y - obs.pose.y;
    if (dx * dx + dy * dy < r2 && near_.size() < near_.capacity()) near_.push_back(p);
  }
}

bool SafetyShield::sweep_hits(const Pose& q, double v, double w, double margin) const {
  if (near_.empty()) return false;
  const double speed = std::abs(v) + std::abs(w) * sweep_r_;
  const double step = kStepFraction * robot_.radius;
  const int n = std::clamp(static_cast<int>(std::ceil(speed * horizon_ / step)), 1, kMaxChecks);
  const double s0 = std::sin(q.theta), c0 = std::cos(q.theta);
  for (int k = 1; k <= n; ++k) {
    const Pose p = integrate_unicycle(q, s0, c0, v, w, horizon_ * k / n);
    const double s = std::sin(p.theta), c = std::cos(p.theta);
    for (const Vec2& o : near_) {
      const double dx = o.x - p.x, dy = o.y - p.y;
      if (inside(c * dx + s * dy, -s * dx + c * dy, margin)) return true;
    }
  }
  return false;
}

void SafetyShield::limit(double prev_v, double prev_w, double cv, double cw, double& ov, double& ow) const {
  const RobotConfig& r = robot_;
  const double v_lo = r.drive.reverse ? -r.v_max : 0.0;
  ov = std::clamp(cv, v_lo, r.v_max);
  ow = std::clamp(cw, -r.omega_max, r.omega_max);
  if (std::isfinite(r.v_accel)) {
    const double dv = r.v_accel * r.dt;
    ov = std::clamp(ov, std::max(v_lo, prev_v - dv), std::min(r.v_max, prev_v + dv));
  }
  if (std::isfinite(r.omega_accel)) {
    const double dw = r.omega_accel * r.dt;
    ow = std::clamp(ow, std::max(-r.omega_max, prev_w - dw), std::min(r.omega_max, prev_w + dw));
  }
}

bool SafetyShield::filter(const Observation& obs, double prev_v, double prev_w, double& v, double& w) {
  gather(obs);
  const Pose& q = obs.pose;
  double m = margin_;
  {
    const double s = std::sin(q.theta), c = std::cos(q.theta);
    for (const Vec2& o : near_) {
      const double dx = o.x - q.x, dy = o.y - q.y;
      if (inside(c * dx + s * dy, -s * dx + c * dy, m)) {
        m = 0.0;
        break;
      }
    }
  }
  double cv, cw;
  if (escaping_) {
    limit(prev_v, prev_w, -reverse_, 0.0, cv, cw);
    if (norm(Vec2{q.x, q.y} - escape_from_) < escape_dist_ && !sweep_hits(q, cv, cw, m)) {
      v = cv;
      w = cw;
      return true;
    }
    escaping_ = false;
  }
  if (!sweep_hits(q, v, w, m)) return false;
  const double cand[4][2] = {{v, 0.5 * w}, {v, 0.0}, {0.0, w}, {-reverse_, 0.0}};
  for (int k = 0; k < 4; ++k) {
    if (k == 3 && reverse_ <= 0) break;
    limit(prev_v, prev_w, cand[k][0], cand[k][1], cv, cw);
    if (!sweep_hits(q, cv, cw, m)) {
      if (k == 3 && escape_dist_ > 0) {
        escaping_ = true;
        escape_from_ = Vec2{q.x, q.y};
      }
      v = cv;
      w = cw;
      return true;
    }
  }
  limit(prev_v, prev_w, 0.0, 0.0, v, w);  // nothing clear: stand (as still as the limits allow)
  return true;
}

}  // namespace iaofc::sim
