// A fixed-size ring of recent ray hit points (world frame) the baselines plan against:
// three rays see little, so DWA and APF remember what they saw for the last few steps.
#pragma once
#include <vector>

#include "iaofc/sim/controller.hpp"

namespace iaofc::sim {

class ObstacleMemory {
 public:
  explicit ObstacleMemory(int steps = 20) : points_(static_cast<std::size_t>(steps > 0 ? steps : 1) * kNumRays) {}
  void clear() { count_ = 0; head_ = 0; }
  // Adds the hit points of this observation's rays (misses are skipped).
  void add(const Observation& obs, const RobotConfig& robot);
  std::size_t size() const { return count_; }
  Vec2 operator[](std::size_t i) const { return points_[i]; }

 private:
  std::vector<Vec2> points_;
  std::size_t count_ = 0, head_ = 0;
};

}  // namespace iaofc::sim
