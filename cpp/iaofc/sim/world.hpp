// World: a validated Map built into a Box2D 2.4 world (static obstacles as convex-piece
// fixtures, the boundary as a chain loop) plus the moving obstacles as Box2D shapes whose
// transforms follow their closed-form motion. Answers the queries an episode needs: rays,
// swept disc collision, clearance. Box2D works at `scale` Box2D units per map unit; nothing
// outside World sees Box2D units.
//
// Build once per (thread, map) and reuse: set_time(0) resets it for the next episode in
// well under a microsecond. Not thread-safe: one World per thread. Lives on the heap
// (b2World is ~100 KB); not copyable.
#pragma once
#include <memory>
#include <vector>

#include "iaofc/sim/guidance.hpp"
#include "iaofc/sim/laser.hpp"
#include "iaofc/sim/map.hpp"
#include "iaofc/sim/robot.hpp"
#include "iaofc/sim/sensors.hpp"

namespace iaofc::sim {

struct RayHit {
  double distance = 0.0;        // from the ray origin, map units (range if nothing was hit)
  int obstacle = kNoObstacle;   // id as in sensors.hpp
};

// Box2D units per map unit when none is given: 0.1 for maps whose larger side is at least
// 500 (the paper's maps: so their results are unchanged), else 50 / larger side (at most
// 10), so that a metre-scale map (BARN: 8 x 16 m, cylinders of radius 0.075) spans 50 Box2D
// units and its smallest features stay far above Box2D's linear slop (0.005).
double default_world_scale(const Map& map);

// What World::clearance(c, r, hint) keeps between calls on the same World with the same r: the
// static part of the last clearance (the map edge and the static obstacles, without the moving
// ones) and where it was measured. The clearance is 1-Lipschitz in the centre, so it bounds the
// next call's static part. Reset (valid = false) when the World or r changes.
struct ClearanceHint {
  bool valid = false;
  Vec2 center;
  double radius = 0.0;
  double static_clearance = 0.0;
};

class World {
 public:
  // Validates the map (std::invalid_argument naming the JSON path) before touching Box2D.
  // scale == 0: default_world_scale(map).
  explicit World(const Map& map, double scale = 0.0);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const Map& map() const;
  double scale() const;

  // Moves the dynamic obstacles to their poses at time t (s). set_time(0) = reset.
  void set_time(double t);
  // The world's time at t = 0 (the moving obstacles are placed at offset + t): an episode's
  // phase. 0 by default; kept by set_time and reset.
  void set_time_offset(double offset);
  double time_offset() const;
  void reset() { set_time(0.0); }
  double time() const;

  std::size_t num_dynamic() const;
  // Position (of the shape's reference point) and angle (radians) of dynamic obstacle j
  // at the current time.
  Pose dynamic_pose(std::size_t j) const;

  // Closest hit of the ray from `from` in direction `angle` (radians) up to `range`.
  RayHit cast_ray(Vec2 from, double angle, double range) const;
  // The same with cos(angle) and sin(angle) given (the caller has them already).
  RayHit cast_ray(Vec2 from, double angle, double cos_angle, double sin_angle, double range) const;
  // The robot's three rays from its rim (see sensors.hpp for order and normalisation).
  RayReadings sense(const Pose& q, const RobotConfig& robot) const;
  // The same; trig: sin and cos of q.theta if the caller has them (used when trig->of(q.theta)),
  // else filled in for the caller (the front ray computes them).
  RayReadings sense(const Pose& q, const RobotConfig& robot, HeadingTrig* trig) const;

  // Does a disc of radius r at c overlap an obstacle or leave the map (current time)?
  bool disc_collides(Vec2 c, double r) const;
  // Does the robot's body at q (robot.footprint; the disc of robot.radius for the disc) overlap
  // an obstacle or leave the map (current time)?
  bool body_collides(const Pose& q, const RobotConfig& robot) const;
  // Swept test over one control period starting at the current time: the disc moving
  // along the arc (v, omega) for robot.dt while the dynamic obstacles move too, checked at
  // sub-steps no longer than substep_fraction * radius of relative motion. Returns the
  // fraction of dt of the first colliding sub-step, or a negative number if none. end, if
  // given, receives integrate_unicycle(q, v, omega, f * dt) for that fraction f (1 if none),
  // the pose the sweep computed there (the same bits), so the caller need not integrate again.
  // trig: in, sin and cos of q.theta if trig->of(q.theta); out, those of end->theta when the
  // sweep computed them (else not valid).
  // A footprint of boxes is swept the same way with its heading: sub-steps no longer than
  // substep_fraction * radius of any body point's motion (|v| + |omega| * circumradius) plus the
  // obstacles' (so a body point moves at most that far between two tests).
  // vy: the body's sideways velocity (a skid's drift, DriveModel): the motion is then
  // integrate_planar's, the sub-steps bounded by hypot(v, vy) instead of |v|; 0: the arc above.
  double sweep_collides(const Pose& q, double v, double omega, const RobotConfig& robot,
                        double substep_fraction = 0.25, Pose* end = nullptr, HeadingTrig* trig = nullptr,
                        double vy = 0.0) const;
  // Distance from the disc's rim to the nearest obstacle or map edge (current time);
  // negative if overlapping the map edge, 0 if touching or overlapping an obstacle.
  double clearance(Vec2 c, double r) const;
  // The same value, warm-started by hint (see ClearanceHint) when it is valid, and hint updated
  // for the next call: the static part (edge and static obstacles) is searched only within
  // hint->static_clearance + |c - hint->center| (+ a float margin), which bounds it, so the
  // search takes one box query instead of an expanding series. hint = nullptr: clearance(c, r).
  double clearance(Vec2 c, double r, ClearanceHint* hint) const;
  // Rays and bounding-box queries walk a flat copy of Box2D's static broad-phase tree in
  // Box2D's own order (the same hits, ties and candidates). on = true: through Box2D's
  // b2World::RayCast and QueryAABB instead (the reference the copy is tested against; slower).
  void set_box2d_queries(bool on);
  // The static geometry as the scan sensor sees it (built with the World).
  const LaserScene& laser_scene() const;
  // The guidance path at this planning clearance and grid resolution (shortest_free_path),
  // planned on first use and kept for the World's life, so the episodes of a batch on one
  // thread plan once. Throws std::invalid_argument naming the map when there is no path.
  const GuidancePath& guidance_path(double clearance, double resolution, double inflation = 0.0,
                                    double inflation_weight = 0.0) const;

 private:
  double sweep_boxes(const Pose& q, double v, double omega, const RobotConfig& robot, double substep_fraction,
                     Pose* end, HeadingTrig* trig, double vy) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace iaofc::sim
