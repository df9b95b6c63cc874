#include "iaofc/sim/obstacle_memory.hpp"

#include <cmath>

#include "iaofc/core/pi.hpp"

namespace iaofc::sim {

void ObstacleMemory::add(const Observation& obs, const RobotConfig& robot) {
  using core::kDeg;
  const double offsets[kNumRays] = {robot.ray_angle_deg * kDeg, 0.0, -robot.ray_angle_deg * kDeg};
  for (int i = 0; i < kNumRays; ++i) {
    if (obs.rays.obstacle[i] == kNoObstacle || obs.rays.range[i] >= 1.0) continue;
    const double a = obs.pose.theta + offsets[i];
    const double d = robot.radius + obs.rays.range[i] * robot.ray_range;
    points_[head_] = {obs.pose.x + d * std::cos(a), obs.pose.y + d * std::sin(a)};
    head_ = (head_ + 1) % points_.size();
    if (count_ < points_.size()) ++count_;
  }
}

}  // namespace iaofc::sim
