#include "iaofc/sim/apf.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "iaofc/core/number_text.hpp"

namespace iaofc::sim {
using core::number_text;
namespace {
void non_negative(double x, const char* name) {
  if (!(std::isfinite(x) && x >= 0)) throw std::invalid_argument(std::string(name) + ": must be >= 0, got " + number_text(x));
}
}  // namespace

APF::APF(APFParams p) : p_(p), e_(p) {
  if (!(std::isfinite(p.attractive_gain) && p.attractive_gain > 0)) throw std::invalid_argument("attractive_gain: must be > 0");
  if (!std::isnan(p.repulsive_gain)) non_negative(p.repulsive_gain, "repulsive_gain");
  if (!std::isnan(p.influence) && !(std::isfinite(p.influence) && p.influence > 0))
    throw std::invalid_argument("influence: must be > 0");
  if (!(std::isfinite(p.heading_gain) && p.heading_gain > 0)) throw std::invalid_argument("heading_gain: must be > 0");
  non_negative(p.tangential, "tangential");
  if (p.memory_steps < 1 || p.memory_steps > 10000) throw std::invalid_argument("memory_steps: must be in [1, 10000]");
  memory_ = ObstacleMemory(p.memory_steps);  // sized only once validated
}

void APF::reset(const EpisodeContext& ctx) {
  robot_ = ctx.robot;
  e_ = p_;
  const double s = robot_.radius / 5.0;  // 1 for the paper's robot: exactly 600 and 50
  if (std::isnan(p_.repulsive_gain)) e_.repulsive_gain = 600.0 * (s * s * s);
  if (std::isnan(p_.influence)) e_.influence = 50.0 * s;
  memory_.clear();
}

Command APF::command(const Observation& obs) {
  const APFParams& p_ = e_;  // the effective parameters
  // With a scan sensor the current scan's hit points replace the remembered hits of the three readings.
  if (!obs.scan) memory_.add(obs, robot_);
  const Vec2 pos{obs.pose.x, obs.pose.y};
  const Vec2 g = obs.goal - pos;
  const double gd = norm(g);
  const Vec2 goal_dir = gd > 0 ? (1.0 / gd) * g : Vec2{std::cos(obs.pose.theta), std::sin(obs.pose.theta)};
  Vec2 f = p_.attractive_gain * goal_dir;
  const std::size_t count = obs.scan ? obs.scan->points.size() : memory_.size();
  // A scan has far more points than the ray memory: each counts for the memory's capacity
  // over the beams, so the total repulsion stays on the scale the gains were set for.
  const double weight = obs.scan ? static_cast<double>(p_.memory_steps * kNumRays) /
                                       std::max(1, static_cast<int>(obs.scan->range.size()))
                                 : 1.0;
  for (std::size_t m = 0; m < count; ++m) {
    const Vec2 away = pos - (obs.scan ? obs.scan->points[m] : memory_[m]);
    const double dc = norm(away);
    const double d = std::max(1e-3, dc - robot_.radius);
    if (d >= p_.influence || dc <= 0) continue;
    const double mag = weight * p_.repulsive_gain * (1.0 / d - 1.0 / p_.influence) / (d * d);
    const Vec2 u = (1.0 / dc) * away;
    Vec2 perp{-u.y, u.x};  // sideways, on the goal's side
    if (dot(perp, goal_dir) < 0) perp = -1.0 * perp;
    f = f + mag * u + (p_.tangential * mag) * perp;
  }
  const double desired = std::atan2(f.y, f.x);
  const double err = wrap_angle(desired - obs.pose.theta);
  Command c;
  c.omega = std::clamp(p_.heading_gain * err, -robot_.omega_max, robot_.omega_max);
  const double d_obs = std::min(obs.dfront(), std::min(obs.dleft(), obs.dright()));
  c.v = robot_.v_max * std::clamp(d_obs / 0.5, 0.2, 1.0) * std::max(0.1, std::cos(err));
  return c;
}

std::unique_ptr<Controller> APF::clone() const { return std::make_unique<APF>(*this); }

}  // namespace iaofc::sim
