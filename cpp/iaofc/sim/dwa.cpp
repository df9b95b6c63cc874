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
// Rollout steps of dt, but at most kMaxRollout of them (a tiny dt or a long horizon would
// otherwise make one command take hours): then horizon / kMaxRollout each.
constexpr double kMaxRollout = 1000;
int rollout_steps(double horizon, double dt) {
  return static_cast<int>(std::clamp(std::ceil(horizon / dt), 1.0, kMaxRollout));
}
double square(double x) { return x * x; }
// Intervals a rollout's bisection keeps open at once, at most (the pending right halves of
// at most ten halvings: a rollout has at most kMaxRollout = 1000 poses).
constexpr int kMaxDepth = 16;
// norm(d) <= reach, decided from d's squared length where that is far from the boundary (the
// exact hypot only within rounding of it).
bool within(Vec2 d, double reach) {
  const double d2 = d.x * d.x + d.y * d.y, r2 = reach * reach;
  if (d2 < r2 * (1.0 - 1e-9)) return true;
  if (d2 > r2 * (1.0 + 1e-9)) return false;
  return norm(d) <= reach;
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
  const std::size_t points = static_cast<std::size_t>(p_.memory_steps) * kNumRays +
                             static_cast<std::size_t>(std::max(0, ctx.scan_beams));
  near_.reserve(points);
  nearest_.reserve(points);
  const std::size_t steps = static_cast<std::size_t>(rollout_steps(e_.horizon, r.dt));
  arc_.reserve(static_cast<std::size_t>(p_.omega_samples) * steps);
  roll_lb_.reserve(steps);
}

Command DWA::command(const Observation& obs) {
  const DWAParams& p_ = e_;  // the effective parameters
  // With a scan sensor the current scan's hit points replace the remembered hits of the three readings.
  if (!obs.scan) memory_.add(obs, robot_);
  const double dt = robot_.dt;
  const double v_lo = std::max(0.0, obs.v - p_.v_accel * dt), v_hi = std::min(robot_.v_max, obs.v + p_.v_accel * dt);
  const double w_lo = std::max(-robot_.omega_max, obs.omega - p_.omega_accel * dt);
  const double w_hi = std::min(robot_.omega_max, obs.omega + p_.omega_accel * dt);
  const int n_roll = rollout_steps(p_.horizon, dt);
  const double roll_dt = std::ceil(p_.horizon / dt) > kMaxRollout ? p_.horizon / kMaxRollout : dt;
  // Only remembered points a rollout can come near matter.
  const double reach = v_hi * p_.horizon + robot_.radius + p_.clearance_cap;
  near_.clear();
  const Vec2 here{obs.pose.x, obs.pose.y};
  if (obs.scan) {
    // Every beam's hit point, thinned along the scan to one per quarter radius (neighbouring
    // beams on one obstacle are millimetres apart; the rollouts cost points x samples).
    const double gap2 = 0.0625 * robot_.radius * robot_.radius;
    for (const Vec2& pnt : obs.scan->points) {
      if (!within(pnt - here, reach)) continue;
      if (!near_.empty()) {
        const double dx = pnt.x - near_.back().x, dy = pnt.y - near_.back().y;
        if (dx * dx + dy * dy < gap2) continue;
      }
      near_.push_back(pnt);
    }
  } else {
    for (std::size_t m = 0; m < memory_.size(); ++m)
      if (within(memory_[m] - here, reach)) near_.push_back(memory_[m]);
  }
  // Exact nearest distances over the region the rollouts can reach; beyond the clearance
  // cap (with a margin far above rounding) a point changes no clearance.
  nearest_.reset(near_, here, v_hi * n_roll * roll_dt * (1.0 + 1e-9) + 1e-9, robot_.radius,
                 (p_.clearance_cap + robot_.radius) * (1.0 + 1e-6) + 1e-9);
  // A rollout's poses depend on v only through v itself: the headings' sines and cosines
  // depend on (omega, k) alone, so they are computed once per omega and reused for every v,
  // with the operations of integrate_unicycle (so the same bits).
  const Pose& q0 = obs.pose;
  const double sin_q = std::sin(q0.theta), cos_q = std::cos(q0.theta);
  const int nw = p_.omega_samples;
  arc_.resize(static_cast<std::size_t>(nw) * static_cast<std::size_t>(n_roll));
  for (ArcStep& a : arc_) a.ready = false;
  // Step k of omega sample j, computed on first use (most poses are never queried).
  auto arc_step = [&](int j, int k) -> const ArcStep& {
    ArcStep& a = arc_[static_cast<std::size_t>(j) * static_cast<std::size_t>(n_roll) + static_cast<std::size_t>(k - 1)];
    if (a.ready) return a;
    const double w = w_lo + (w_hi - w_lo) * j / (nw - 1);
    a.t = k * roll_dt;
    const double dth = w * a.t;
    a.theta = q0.theta + dth;
    a.straight = std::abs(dth) < 1e-9;
    if (a.straight) {
      const double mid = q0.theta + 0.5 * dth;
      a.dx = std::cos(mid);  // x += v t cos(mid), y += v t sin(mid)
      a.dy = std::sin(mid);
    } else {
      a.dx = std::sin(a.theta) - sin_q;  // x += (v / w) (sin - sin_q), y -= (v / w) (cos - cos_q)
      a.dy = std::cos(a.theta) - cos_q;
    }
    a.ready = true;
    return a;
  };
  // Beyond this squared distance a pose is surely at least safety_margin clear (unless the
  // cap itself is below the margin: then every pose is unsafe).
  const double unsafe_d2 = p_.clearance_cap < p_.safety_margin
                               ? std::numeric_limits<double>::infinity()
                               : square((p_.safety_margin + robot_.radius) * (1.0 + 1e-6) + 1e-9);
  // Skipping poses (below): distances beyond these are surely safe, and beyond the cutoff
  // nearest_ is exact (just under it, by the margin of its cutoff); an absolute slack far
  // above the rounding of positions and distances.
  const double unsafe_distance = std::isfinite(unsafe_d2) ? std::sqrt(unsafe_d2) * (1.0 + 1e-9) : unsafe_d2;
  const double exact_below = p_.clearance_cap + robot_.radius;
  const double slack = 1e-9 * (1.0 + std::abs(q0.x) + std::abs(q0.y) + v_hi * n_roll * roll_dt);
  roll_lb_.resize(static_cast<std::size_t>(n_roll));
  const double v_move = 0.05 * robot_.v_max;  // standing still is never chosen while moving is safe
  double best = -std::numeric_limits<double>::infinity();
  Command out;
  for (int i = 0; i < p_.v_samples; ++i) {
    const double v = v_lo + (v_hi - v_lo) * i / (p_.v_samples - 1);
    if (v < v_move && v_hi >= v_move) continue;
    for (int j = 0; j < nw; ++j) {
      const double w = w_lo + (w_hi - w_lo) * j / (nw - 1);
      const double r = w != 0.0 ? v / w : 0.0;  // used on arcs only (there w != 0)
      // Roll out the arc: the closest point, and how far the robot gets before coming within
      // the safety margin of one. The clearance min(cap, sqrt(d2) - radius) grows with d2 (each
      // operation is monotonic), so the smallest is the one of the smallest distance, and the
      // safety test is needed only for d2 near enough to fail it.
      double min_dist = std::numeric_limits<double>::infinity();
      int first_unsafe = n_roll + 1;
      // Pose k (integrate_unicycle's operations, so its bits).
      auto pose = [&](int k) {
        const ArcStep& a = arc_step(j, k);
        return a.straight ? Pose{q0.x + v * a.t * a.dx, q0.y + v * a.t * a.dy, a.theta}
                          : Pose{q0.x + r * a.dx, q0.y - r * a.dy, a.theta};
      };
      // The exact query of pose k; afterwards roll_lb_[k - 1] is a lower bound of its true
      // distance to the nearest point (the answer, or the cutoff below which it is exact).
      auto query = [&](int k) {
        const Pose qk = pose(k);
        const double d2 = nearest_.d2(qk.x, qk.y), d = std::sqrt(d2);
        min_dist = d < min_dist ? d : min_dist;
        if (k < first_unsafe && d2 <= unsafe_d2 && std::min(p_.clearance_cap, d - robot_.radius) < p_.safety_margin)
          first_unsafe = k;
        roll_lb_[k - 1] = std::min(d, exact_below);
      };
      // The first and last pose, then the rest by bisection: between two queried poses the
      // distance moves at most `step` a pose (the robot travels v roll_dt along the arc), so
      // on the poses between them it is at least the crossing of the two bounds; where that
      // stays above the smallest distance so far and outside the safety margin (or after the
      // first unsafe pose), none of them can change the clearance or the free run.
      const double step = v * roll_dt * (1.0 + 1e-6) + slack;
      // How far a computed pose may be from the exact arc through (v, w, t): the rounding of
      // r (sin - sin_q), which cancels for tiny turns (r = v / w is then huge), and of the
      // heading and the start; generous (about 9 units in the last place of each term).
      const double t_max = n_roll * roll_dt;
      const double pos_err = 1e-15 * ((std::abs(r) + v * t_max) * (1.0 + std::abs(q0.theta) + std::abs(w) * t_max) +
                                      std::abs(q0.x) + std::abs(q0.y));
      query(1);
      if (n_roll > 1) query(n_roll);
      int stack[2 * kMaxDepth], top = 0;  // open intervals (a, b) of unqueried poses, a and b queried
      if (n_roll > 2) {
        stack[top++] = 1;
        stack[top++] = n_roll;
      }
      while (top > 0) {
        const int b = stack[--top], a = stack[--top];
        const double lower = 0.5 * (roll_lb_[a - 1] + roll_lb_[b - 1] - (b - a) * step) - 2.0 * pos_err;
        const bool above_min = lower > min_dist * (1.0 + 1e-9) + slack;
        const bool safe = a >= first_unsafe || lower > unsafe_distance;
        if (above_min && safe) continue;
        const int m = a + (b - a) / 2;
        query(m);
        if (b - m >= 2) {
          stack[top++] = m;
          stack[top++] = b;
        }
        if (m - a >= 2) {  // the left half first
          stack[top++] = a;
          stack[top++] = m;
        }
      }
      const double free_run =
          first_unsafe <= n_roll ? v * (first_unsafe - 1) * roll_dt : std::numeric_limits<double>::infinity();
      const Pose q = pose(n_roll);
      const double clear = std::min(p_.clearance_cap, min_dist - robot_.radius);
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
