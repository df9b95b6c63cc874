// Global guidance: instead of the goal itself, every controller steers towards a look-ahead
// point on a path planned once on the static map (shortest_free_path at the robot's radius
// plus a margin), as move_base pairs a global planner with a local one.
#pragma once
#include <cmath>
#include <vector>

#include "iaofc/sim/geometry.hpp"

namespace iaofc::sim {

enum class GuidanceMode { Goal, Path };

// NaN = derived from the robot: lookahead 6 radius, margin 0.25 radius, resolution
// (radius + margin) / 4.
struct GuidanceOptions {
  GuidanceMode mode = GuidanceMode::Goal;
  double lookahead = NAN;   // map units along the path ahead of the robot's progress
  double margin = NAN;      // planning clearance = radius + margin
  double resolution = NAN;  // planning grid cell size
  // Prefer clearance (shortest_free_path's inflation): 0 = the plain shortest path.
  double inflation = 0.0;         // map units beyond the planning clearance
  double inflation_weight = NAN;  // NaN = kDefaultInflationWeight
};

// The step-cost factor beside the blocked cells with inflation (1 + weight).
constexpr double kDefaultInflationWeight = 4.0;

// A planned polyline with its cumulative arc length.
struct GuidancePath {
  Polygon points;
  std::vector<double> s;  // s[i] = length up to points[i]
  double length = 0.0;
  explicit GuidancePath(Polygon pts = {});
  Vec2 at(double arc) const;  // the point at arc length `arc` (clamped to [0, length])
};

// Progress along a GuidancePath: monotone (never decreases), the projection of the robot's
// position onto the path within a window ahead of the current progress (up to twice the
// look-ahead further), so a path that doubles back near itself cannot make it jump.
class PathFollower {
 public:
  void reset(const GuidancePath* path) { path_ = path; progress_ = 0.0; seg_ = 0; }
  // Updates the progress from pos; returns the look-ahead point at progress + lookahead.
  Vec2 update(Vec2 pos, double lookahead);
  double progress() const { return progress_; }
  // (length - progress) / length, the remaining share of the path (0 for an empty path).
  double remaining_fraction() const;

 private:
  const GuidancePath* path_ = nullptr;
  double progress_ = 0.0;
  std::size_t seg_ = 0;
};

}  // namespace iaofc::sim
