// SafetyShield: a body-aware check of each command against the scan, between the controller
// and the drive (RobotConfig::shield_horizon > 0; off by default).
//
// Why: a controller that sees three sector distances from the disc's rim does not know where
// a rectangular body's corners are; turning in place next to clutter sweeps them into
// obstacles the readings call clear (docs/barn.md). The shield rolls the footprint (inflated
// by shield_margin) along the arc of a command for shield_horizon seconds against the scan's
// hit points (from the first period on: a body already within the margin of a point is
// checked without the margin) and, if it would touch one, takes the first of these that would not: the
// command with half its turn, straight on, the turn alone, backing straight at shield_reverse
// (when the drive may reverse), standing still. Each candidate is first limited by the
// acceleration limits, as the loop will limit it. The scan is the sensor's only: the shield
// knows no map. Deterministic; nothing allocated per step once configured.
#pragma once
#include <vector>

#include "iaofc/sim/controller.hpp"

namespace iaofc::sim {

class SafetyShield {
 public:
  // At reset: the body, limits and shield options of robot (throws std::invalid_argument naming
  // a bad option, or shield_horizon when the robot has no scan sensor: scan_beams == 0).
  void configure(const RobotConfig& robot, int scan_beams);
  bool enabled() const { return horizon_ > 0; }
  // Replaces (v, w) (already within the robot's limits, prev_*: the last period's command) by
  // the first candidate whose sweep stays clear of obs.scan's points. Returns true if it changed.
  bool filter(const Observation& obs, double prev_v, double prev_w, double& v, double& w);
  // True if the body following (v, w) from q for the horizon touches a nearby point (the points
  // kept by gather()); exposed for tests.
  // margin: the inflation (the filter uses shield_margin, or 0 when the body is already within
  // shield_margin of a point, so that moving away stays possible).
  bool sweep_hits(const Pose& q, double v, double w, double margin) const;
  // Keeps the scan points within reach of the body over the horizon at speed |v| <= v_max.
  void gather(const Observation& obs);

 private:
  bool inside(double lx, double ly, double margin) const;
  void limit(double prev_v, double prev_w, double cv, double cw, double& ov, double& ow) const;
  RobotConfig robot_;
  double horizon_ = 0.0, margin_ = 0.0, reverse_ = 0.0, reach_ = 0.0, sweep_r_ = 0.0;
  std::vector<Vec2> near_;  // reserved at configure (scan_beams)
  // Escape: once every forward candidate hits, back up straight until shield_escape from where
  // it started (or the rear is blocked), then hand back to the controller.
  bool escaping_ = false;
  Vec2 escape_from_;
  double escape_dist_ = 0.0;
};

}  // namespace iaofc::sim
