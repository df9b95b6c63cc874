#include "iaofc/sim/body.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace iaofc::sim {

double Footprint::circumradius() const {
  if (is_disc()) return 0.0;
  double r = 0.0;
  for (int k = 0; k < count; ++k) {
    const BodyBox& b = boxes[static_cast<std::size_t>(k)];
    r = std::max(r, std::hypot(std::abs(b.x) + b.half_x, std::abs(b.y) + b.half_y));
  }
  return r;
}

Footprint jackal_footprint() {
  Footprint f;
  f.kind = FootprintKind::Boxes;
  f.count = 5;
  f.boxes[0] = {0.0, 0.0, 0.210, 0.155};  // chassis 0.420 x 0.310
  // Wheels: radius 0.098 (0.196 long in the plane), width 0.040, at the wheelbase and track.
  int k = 1;
  for (double x : {0.131, -0.131})
    for (double y : {0.18780, -0.18780}) f.boxes[static_cast<std::size_t>(k++)] = {x, y, 0.098, 0.020};
  return f;
}

Footprint footprint_named(const char* name) {
  if (std::strcmp(name, "disc") == 0) return Footprint{};
  if (std::strcmp(name, "jackal") == 0) return jackal_footprint();
  throw std::invalid_argument(std::string("footprint: expected 'disc' or 'jackal', got '") + name + "'");
}

const char* footprint_name(const Footprint& f) {
  if (f.is_disc()) return "disc";
  const Footprint j = jackal_footprint();
  if (f.count == j.count) {
    bool same = true;
    for (int k = 0; k < f.count; ++k) {
      const BodyBox &a = f.boxes[static_cast<std::size_t>(k)], &b = j.boxes[static_cast<std::size_t>(k)];
      same = same && a.x == b.x && a.y == b.y && a.half_x == b.half_x && a.half_y == b.half_y;
    }
    if (same) return "jackal";
  }
  return "boxes";
}

PlacedBox place_box(const BodyBox& b, double px, double py, double s, double c) {
  PlacedBox out;
  out.ux = {c, s};
  out.uy = {-s, c};
  const Vec2 centre{px + c * b.x - s * b.y, py + s * b.x + c * b.y};
  const Vec2 ex = b.half_x * out.ux, ey = b.half_y * out.uy;
  out.corner[0] = centre - ex - ey;
  out.corner[1] = centre + ex - ey;
  out.corner[2] = centre + ex + ey;
  out.corner[3] = centre - ex + ey;
  return out;
}

bool box_overlaps_circle(const PlacedBox& b, Vec2 c, double r) {
  // The nearest point of the box to c, in the box's axes (corner 0 is its (-, -) corner).
  const Vec2 d = c - b.corner[0];
  const double lx = norm(b.corner[1] - b.corner[0]), ly = norm(b.corner[3] - b.corner[0]);
  const double u = std::clamp(dot(d, b.ux), 0.0, lx), v = std::clamp(dot(d, b.uy), 0.0, ly);
  const Vec2 q = b.corner[0] + u * b.ux + v * b.uy;
  const Vec2 e = c - q;
  return dot(e, e) < r * r;
}

bool box_overlaps_convex(const PlacedBox& b, const Vec2* poly, const Vec2* normals, int n) {
  // Separating axes: the polygon's edge normals, then the box's two axes.
  for (int k = 0; k < n; ++k) {
    const double edge = dot(poly[k], normals[k]);
    double lo = HUGE_VAL;
    for (const Vec2& p : b.corner) lo = std::min(lo, dot(p, normals[k]));
    if (lo >= edge) return false;
  }
  for (const Vec2& axis : {b.ux, b.uy}) {
    double blo = HUGE_VAL, bhi = -HUGE_VAL, plo = HUGE_VAL, phi = -HUGE_VAL;
    for (const Vec2& p : b.corner) {
      const double s = dot(p, axis);
      blo = std::min(blo, s);
      bhi = std::max(bhi, s);
    }
    for (int k = 0; k < n; ++k) {
      const double s = dot(poly[k], axis);
      plo = std::min(plo, s);
      phi = std::max(phi, s);
    }
    if (bhi <= plo || phi <= blo) return false;
  }
  return true;
}

bool box_leaves(const PlacedBox& b, double width, double height) {
  for (const Vec2& p : b.corner)
    if (p.x < 0 || p.y < 0 || p.x > width || p.y > height) return true;
  return false;
}

}  // namespace iaofc::sim
