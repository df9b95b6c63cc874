#include "iaofc/sim/apf.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace iaofc::sim {
namespace {
void non_negative(double x, const char* name) {
  if (!(std::isfinite(x) && x >= 0)) throw std::invalid_argument(std::string(name) + ": must be >= 0, got " + std::to_string(x));
}
}  // namespace

APF::APF(APFParams p) : p_(p) {
  if (!(std::isfinite(p.attractive_gain) && p.attractive_gain > 0)) throw std::invalid_argument("attractive_gain: must be > 0");
  non_negative(p.repulsive_gain, "repulsive_gain");
  if (!(std::isfinite(p.influence) && p.influence > 0)) throw std::invalid_argument("influence: must be > 0");
  if (!(std::isfinite(p.heading_gain) && p.heading_gain > 0)) throw std::invalid_argument("heading_gain: must be > 0");
  non_negative(p.tangential, "tangential");
  if (p.memory_steps < 1 || p.memory_steps > 10000) throw std::invalid_argument("memory_steps: must be in [1, 10000]");
  memory_ = ObstacleMemory(p.memory_steps);  // sized only once validated
}

void APF::reset(const EpisodeContext& ctx) {
  robot_ = ctx.robot;
  memory_.clear();
}

Command APF::command(const Observation& obs) {
  memory_.add(obs, robot_);
  const Vec2 pos{obs.pose.x, obs.pose.y};
  const Vec2 g = obs.goal - pos;
  const double gd = norm(g);
  const Vec2 goal_dir = gd > 0 ? (1.0 / gd) * g : Vec2{std::cos(obs.pose.theta), std::sin(obs.pose.theta)};
  Vec2 f = p_.attractive_gain * goal_dir;
  for (std::size_t m = 0; m < memory_.size(); ++m) {
    const Vec2 away = pos - memory_[m];
    const double dc = norm(away);
    const double d = std::max(1e-3, dc - robot_.radius);
    if (d >= p_.influence || dc <= 0) continue;
    const double mag = p_.repulsive_gain * (1.0 / d - 1.0 / p_.influence) / (d * d);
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
