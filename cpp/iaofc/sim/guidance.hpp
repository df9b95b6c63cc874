// Global guidance: instead of the goal itself, every controller steers towards a look-ahead
// point on a global path, as move_base pairs a global planner with a local one. Path: the
// path planned once on the true static map (shortest_free_path at the robot's radius plus a
// margin; "known map"). Costmap: the path replanned on a costmap sensed from the laser
// (CostmapGuidance below; docs/sim.md, "Sensed costmap").
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

#include "iaofc/sim/costmap.hpp"
#include "iaofc/sim/geometry.hpp"
#include "iaofc/sim/grid_planner.hpp"

namespace iaofc::sim {

enum class GuidanceMode { Goal, Path, Costmap };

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
  // Costmap only (NaN: move_base's values for the Jackal, scaled by radius / 0.267; resolution
  // above is the cell size): marking and clearing ranges from the sensor, the inscribed radius
  // (NaN: the robot's radius), the inflation radius and cost decay, the replanning rate.
  double obstacle_range = NAN;       // 2.5 m
  double raytrace_range = NAN;       // 3.0 m
  double inscribed_radius = NAN;     // radius
  double inflation_radius = NAN;     // 0.30 m
  double cost_scaling_factor = NAN;  // 10 (costmap_2d's default)
  double replan_hz = NAN;            // kDefaultReplanHz; inf = every control step
};

// The radius the costmap's defaults are scaled by (the Jackal preset's).
constexpr double kCostmapReferenceRadius = 0.267;
constexpr double kDefaultReplanHz = 5.0;

// The step-cost factor beside the blocked cells with inflation (1 + weight).
constexpr double kDefaultInflationWeight = 4.0;

// A planned polyline with its cumulative arc length.
struct GuidancePath {
  Polygon points;
  std::vector<double> s;  // s[i] = length up to points[i]
  double length = 0.0;
  explicit GuidancePath(Polygon pts = {});
  // Replaces the points (no allocation once reserve(n) was called for at least n points).
  void assign(const Vec2* pts, std::size_t n);
  void reserve(std::size_t n) { points.reserve(n); s.reserve(n); }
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
  std::size_t segment() const { return seg_; }  // the segment the progress is on
  // (length - progress) / length, the remaining share of the path (0 for an empty path).
  double remaining_fraction() const;

 private:
  const GuidancePath* path_ = nullptr;
  double progress_ = 0.0;
  std::size_t seg_ = 0;
};

// The profiling clock (EpisodeOptions::profile): CPU seconds of the calling thread, so that
// phases are timed alike on a loaded machine (a system call, ~0.1-0.5 us: profiling only).
double profile_clock();

// What the sensed costmap's guidance did in an episode.
struct GuidanceStats {
  int plans = 0;            // plans made (scheduled and triggered)
  int triggered_plans = 0;  // of which triggered by a newly marked cell on the path
  int failed_plans = 0;     // no path on the costmap (the previous path is kept)
  std::int64_t expanded = 0;  // cells expanded by all plans
  double costmap_time = 0.0;  // wall-clock seconds updating the costmap (with profile only; thread CPU time)
  double planning_time = 0.0; // wall-clock seconds planning (with profile only; thread CPU time)
};

// guidance = costmap: each control step the scan updates a Costmap (the robot starts
// knowing only the map's bounds), then the global path from the robot's cell to the goal's
// (GridPlanner) is replanned when due (every 1 / replan_hz s from the first step) or when a
// cell on the rest of the current path has become inscribed or lethal since it was planned
// (a new mark crossed it); the controller gets the point `lookahead` along the path. The
// path's points are the robot's position, the centres of the cells between, and the goal.
// Without a path (the planner found none) the last one is kept; before the first, the goal
// itself. reset() allocates; update() does not. One per episode stepper (not shared).
class CostmapGuidance {
 public:
  // g: effective options (no NaN). Throws std::invalid_argument naming a bad option.
  void reset(double width, double height, Vec2 goal, const GuidanceOptions& g, double dt, bool profile);
  // One control step at `step` (0, 1, ...): the scan's sensor origin and hit points, the
  // robot's position. Returns the look-ahead point.
  Vec2 update(Vec2 origin, const Vec2* hits, std::size_t n, Vec2 pos, int step);
  // The rest of the current path over the first plan's length, clipped to [0, 1].
  double remaining_fraction() const;
  const Costmap& costmap() const { return costmap_; }
  const GuidancePath& path() const { return path_; }
  const GuidanceStats& stats() const { return stats_; }

 private:
  bool replan(Vec2 pos);
  bool path_blocked() const;
  Costmap costmap_;
  GridPlanner planner_;
  GuidancePath path_;
  PathFollower follower_;
  std::vector<int> cells_;                // the current path's cells
  std::vector<std::uint8_t> cell_costs_;  // their costs when it was planned
  std::vector<Vec2> buf_;
  Vec2 goal_;
  double lookahead_ = 0.0, interval_ = 0.0, dt_ = 0.0, next_time_ = 0.0, first_length_ = 0.0;
  bool have_path_ = false, profile_ = false;
  GuidanceStats stats_;
};

}  // namespace iaofc::sim
