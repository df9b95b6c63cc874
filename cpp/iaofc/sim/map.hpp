// Map: the static obstacles, moving obstacles, start and goal of a navigation world, in map
// units (x right, y up, [0, width] x [0, height]; the edges are walls). Plain data, validated
// by validate_map() with messages that name the JSON path of the first problem.
#pragma once
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "iaofc/sim/geometry.hpp"
#include "iaofc/sim/keyframe_path.hpp"

namespace iaofc::sim {

enum class ShapeKind { Polygon, Circle, Rect };

struct Shape {
  ShapeKind kind = ShapeKind::Circle;
  Polygon points;          // Polygon: simple, any winding, concave allowed
  Vec2 center;             // Circle, Rect
  double radius = 0.0;     // Circle
  Vec2 size;               // Rect: width, height
  double angle_deg = 0.0;  // Rect: rotation, degrees counter-clockwise

  static Shape polygon(Polygon pts);
  static Shape circle(Vec2 center, double radius);
  static Shape rect(Vec2 center, double w, double h, double angle_deg = 0.0);

  // Polygon points or rectangle corners (not meaningful for a circle).
  Polygon outline() const;
  // The point a moving shape carries along its path: the centre, or a polygon's centroid.
  Vec2 reference_point() const;
  // Distance from p to the shape (0 inside).
  double distance_to(Vec2 p) const;
};

enum class MotionMode { Velocity, Once, Bounce, Loop, Keyframes };

// A shape translating without rotating: at constant `velocity` (mode Velocity), or with its
// reference point travelling from where it starts through `waypoints` at `speed`
// (Once: stop at the last; Bounce: back and forth; Loop: back to the start and again), or
// (Keyframes) with its reference point on a looping keyframed path played back as Gazebo does
// (keyframe_path.hpp; the keyframes are absolute positions, the first is the shape's
// reference point, and the path's time is the world's: the episode's plus its phase).
// Most waypoints a moving obstacle may have: its pose lookup walks the path, so a bound
// keeps one control step from taking seconds (as kMaxPolygonPoints does for shapes).
constexpr std::size_t kMaxWaypoints = 1000;

struct DynamicObstacle {
  Shape shape;
  MotionMode mode = MotionMode::Velocity;
  Vec2 velocity;            // map units per second
  Polygon waypoints;        // map units
  double speed = 0.0;       // map units per second
  std::vector<Keyframe> keyframes;  // Keyframes: (t, position) with t from 0, map units
  double duration = 0.0;            // Keyframes: the animation's length (s)
  // Displacement from the initial pose at time t (seconds); closed form, deterministic.
  Vec2 displacement(double t) const;
};

// A DynamicObstacle's motion with its path's segment lengths computed once: displacement(t)
// gives the same bits as DynamicObstacle::displacement(t) (which is this, built per call).
// World keeps one per moving obstacle, so placing the obstacles allocates and measures nothing.
class Motion {
 public:
  Motion() = default;
  explicit Motion(const DynamicObstacle& d);
  Vec2 displacement(double t) const;
  // Bound of the reference point's speed (units/s), for the collision sweep's sub-steps.
  double max_speed() const;
  // Keyframes: the path repeats (its time is the world's, so an episode's phase moves it).
  bool periodic() const { return mode_ == MotionMode::Keyframes; }

 private:
  MotionMode mode_ = MotionMode::Velocity;
  KeyframePath path_;            // Keyframes
  Vec2 velocity_;
  double speed_ = 0.0;
  Vec2 ref_;                     // the shape's reference point
  Polygon points_;               // the waypoints
  std::vector<double> length_;   // length_[k]: previous point (ref for k = 0) -> points_[k]; last: back to ref
  double open_len_ = 0.0;        // ref -> the last waypoint
};

// How far (map units) the start and goal must be from every obstacle and edge by default, so
// that the default robot (radius 5) starts free and the goal is reachable. A map may set its
// own (Map::start_goal_clearance; e.g. 0.3 for BARN's metre-scale worlds).
constexpr double kStartGoalClearance = 5.0;

struct Map {
  std::string name = "map";
  double width = 500.0, height = 500.0;
  Vec2 start{10.0, 10.0};
  std::optional<double> start_heading_deg;  // default: facing the goal
  Vec2 goal{450.0, 450.0};
  std::vector<Shape> obstacles;
  std::vector<DynamicObstacle> dynamic;
  double start_goal_clearance = kStartGoalClearance;  // JSON "start_goal_clearance" (optional)
  // Seconds a reference run takes (JSON "optimal_time", optional; NaN = none): the "barn"
  // episode cost's OT (a BARN world's optimal path at 2 m/s).
  double optimal_time = NAN;

  // Start heading in radians (the given one, or facing the goal).
  double start_heading() const;
};

// Throws std::invalid_argument "<json path>: <problem>" for the first problem, e.g.
// "obstacles[3].points: self-intersecting (edges 2 and 5)", "start: inside obstacles[0]".
// Checks finite numbers, positive sizes, simple polygons that decompose into valid convex
// pieces, every shape inside the map, start and goal inside and clear of every obstacle
// (dynamic ones at t = 0) and the edges by start_goal_clearance, valid motions.
void validate_map(const Map& map);

// "obstacles[i]" / "dynamic[j].shape" problems for one shape, or empty.
std::string shape_problem(const Shape& s, const Map& map);

}  // namespace iaofc::sim
