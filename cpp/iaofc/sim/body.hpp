// The robot's body as it collides: the disc of RobotConfig::radius (the paper's robot) or a set of
// rectangles fixed in the robot frame (the Jackal's chassis and four wheels), tested exactly in
// double precision against the World's convex pieces and circles.
#pragma once
#include <array>

#include "iaofc/sim/geometry.hpp"

namespace iaofc::sim {

struct Pose;

// One rectangle of the body, axis-aligned in the robot frame (x ahead, y to the left): centre
// (x, y) and half-extents along x and y.
struct BodyBox {
  double x = 0.0, y = 0.0, half_x = 0.0, half_y = 0.0;
};

enum class FootprintKind { Disc, Boxes };
constexpr int kMaxBodyBoxes = 8;

struct Footprint {
  FootprintKind kind = FootprintKind::Disc;  // Disc: the disc of RobotConfig::radius
  int count = 0;                             // Boxes: boxes[0, count)
  std::array<BodyBox, kMaxBodyBoxes> boxes{};
  bool is_disc() const { return kind == FootprintKind::Disc; }
  // The farthest body point from the robot's centre (0 for the disc: use the radius).
  double circumradius() const;
};

// The Jackal's collision body (docs/sim.md, "The Jackal"; jackal_description's URDF): chassis
// 0.420 x 0.310 m and four wheels of 0.196 x 0.040 m centred at x = +-0.131, y = +-0.18780 m.
Footprint jackal_footprint();
// "disc" or "jackal"; throws std::invalid_argument naming footprint otherwise.
Footprint footprint_named(const char* name);
const char* footprint_name(const Footprint& f);  // "disc", "jackal" or "boxes"

// A body box placed at a pose: its corners counter-clockwise, and its two edge directions.
struct PlacedBox {
  std::array<Vec2, 4> corner;
  Vec2 ux, uy;  // unit axes (robot frame x and y at this heading)
};
// sin_t, cos_t: of the pose's heading.
PlacedBox place_box(const BodyBox& b, double px, double py, double sin_t, double cos_t);

// Open overlap (touching is not overlap), the same convention as the disc's tests.
bool box_overlaps_circle(const PlacedBox& b, Vec2 c, double r);
// poly: a convex polygon counter-clockwise with its outward unit edge normals.
bool box_overlaps_convex(const PlacedBox& b, const Vec2* poly, const Vec2* normals, int n);
// Does the box reach outside [0, width] x [0, height]?
bool box_leaves(const PlacedBox& b, double width, double height);

}  // namespace iaofc::sim
