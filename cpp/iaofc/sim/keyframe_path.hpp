// KeyframePath: a looping keyframed path played back as Gazebo 9 plays a PoseAnimation
// (gazebo-classic common::Animation with ignition-math4's Spline; ../shared/spec/dynabarn.md):
// time modulo the duration, the segment by lower bound on the keyframe times, a cubic Hermite
// segment with Catmull-Rom tangents by keyframe index (tension 0), the closed-path rule, and a
// jump from the last keyframe to the first when the time wraps. DynaBARN's moving obstacles
// move this way; so may any map's (JSON "keyframes").
#pragma once
#include <cstddef>
#include <vector>

#include "iaofc/sim/geometry.hpp"

namespace iaofc::sim {

struct Keyframe {
  double t = 0.0;  // seconds from the animation's start
  Vec2 p;          // map units
};

// Most keyframes a path may have (the lookup is a binary search; the bound keeps maps sane).
constexpr std::size_t kMaxKeyframes = 10000;
// First and last keyframes this close (map units, per coordinate) make a closed path
// (ignition::math::Spline's rule for its automatic tangents).
constexpr double kClosedPathTolerance = 1e-3;

class KeyframePath {
 public:
  KeyframePath() = default;
  // keys: at least 2, t strictly increasing from 0, finite; duration > 0 (Gazebo's animation
  // length; DynaBARN's equals the last keyframe's time). Throws std::invalid_argument naming
  // the first bad keyframe ("keyframes[3].t: ...").
  KeyframePath(std::vector<Keyframe> keys, double duration);

  // Position at animation time t (s): t is taken modulo the duration first.
  Vec2 position(double t) const;
  // Upper bound of the speed (units/s) over every segment (not the wrap's jump): per segment,
  // each coordinate's derivative is a quadratic in u whose largest magnitude on [0, 1] is
  // exact, the two combined by Pythagoras (at most sqrt 2 above the true peak).
  double max_speed() const { return max_speed_; }
  double duration() const { return duration_; }
  bool closed() const { return closed_; }
  const std::vector<Keyframe>& keys() const { return keys_; }
  const std::vector<Vec2>& tangents() const { return tangent_; }
  bool empty() const { return keys_.empty(); }

 private:
  std::vector<Keyframe> keys_;
  std::vector<Vec2> tangent_;  // Catmull-Rom tangents by index (per unit of u, not of time)
  std::vector<double> times_;  // the keyframes' times, contiguous for the search
  // Segment k as a cubic in u per coordinate, c0 + u (c1 + u (c2 + u c3)): the Hermite form
  // expanded once, so a position is a search and two Horner evaluations.
  struct Cubic {
    Vec2 c0, c1, c2, c3;
    double inv_dt;  // 1 / (t_{k+1} - t_k)
  };
  std::vector<Cubic> cubic_;
  double duration_ = 0.0;
  double max_speed_ = 0.0;
  bool closed_ = false;
};

}  // namespace iaofc::sim
