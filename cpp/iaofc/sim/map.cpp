#include "iaofc/sim/map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "iaofc/core/number_text.hpp"
#include "iaofc/core/pi.hpp"

namespace iaofc::sim {
using core::number_text;
namespace {

using core::kDeg;

bool finite(Vec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); }

bool inside_map(Vec2 p, const Map& m) {
  return p.x >= 0 && p.x <= m.width && p.y >= 0 && p.y <= m.height;
}

}  // namespace

Shape Shape::polygon(Polygon pts) {
  Shape s;
  s.kind = ShapeKind::Polygon;
  s.points = std::move(pts);
  return s;
}
Shape Shape::circle(Vec2 center, double radius) {
  Shape s;
  s.kind = ShapeKind::Circle;
  s.center = center;
  s.radius = radius;
  return s;
}
Shape Shape::rect(Vec2 center, double w, double h, double angle_deg) {
  Shape s;
  s.kind = ShapeKind::Rect;
  s.center = center;
  s.size = {w, h};
  s.angle_deg = angle_deg;
  return s;
}

Polygon Shape::outline() const {
  if (kind == ShapeKind::Polygon) return points;
  if (kind == ShapeKind::Rect) return rect_corners(center, size.x, size.y, angle_deg * kDeg);
  return {};
}

Vec2 Shape::reference_point() const {
  if (kind == ShapeKind::Polygon) return centroid(points);
  return center;
}

double Shape::distance_to(Vec2 p) const {
  if (kind == ShapeKind::Circle) return std::max(0.0, norm(p - center) - radius);
  return point_polygon_distance(p, outline());
}

Vec2 DynamicObstacle::displacement(double t) const { return Motion(*this).displacement(t); }

Motion::Motion(const DynamicObstacle& d) : mode_(d.mode), velocity_(d.velocity), speed_(d.speed) {
  if (mode_ == MotionMode::Keyframes) {
    ref_ = d.shape.reference_point();
    path_ = KeyframePath(d.keyframes, d.duration);
    return;
  }
  if (mode_ == MotionMode::Velocity || d.waypoints.empty()) return;
  // Path: the reference point, then the waypoints (and back to the start for Loop).
  ref_ = d.shape.reference_point();
  points_ = d.waypoints;
  const std::size_t n = points_.size();
  Vec2 a = ref_;
  for (std::size_t k = 0; k <= n; ++k) {
    const Vec2 b = k < n ? points_[k] : ref_;
    length_.push_back(norm(b - a));
    a = b;
  }
  open_len_ = length_[0];
  for (std::size_t k = 0; k + 1 < n; ++k) open_len_ += length_[k + 1];
}

double Motion::max_speed() const {
  if (mode_ == MotionMode::Velocity) return norm(velocity_);
  if (mode_ == MotionMode::Keyframes) return path_.max_speed();
  return speed_;
}

Vec2 Motion::displacement(double t) const {
  if (mode_ == MotionMode::Velocity) return t * velocity_;
  if (mode_ == MotionMode::Keyframes) return path_.position(t) - ref_;
  const std::size_t n = points_.size();
  if (n == 0) return {};
  const double closing = length_[n];
  double s = speed_ * t;
  auto at = [&](double d) -> Vec2 {
    // Walk ref -> w0 -> ... -> w_{n-1} (-> ref) without building the list.
    Vec2 a = ref_;
    for (std::size_t k = 0; k <= n; ++k) {
      const Vec2 b = k < n ? points_[k] : ref_;
      const double l = length_[k];
      if (d <= l || k == n) return l > 0 ? a + std::min(d / l, 1.0) * (b - a) : b;
      d -= l;
      a = b;
    }
    return a;
  };
  if (open_len_ <= 0) return {};
  switch (mode_) {
    case MotionMode::Once: s = std::min(s, open_len_); break;
    case MotionMode::Bounce: s = std::fmod(s, 2 * open_len_); if (s > open_len_) s = 2 * open_len_ - s; break;
    case MotionMode::Loop: s = std::fmod(s, open_len_ + closing); break;
    default: break;
  }
  return at(s) - ref_;
}

double Map::start_heading() const {
  if (start_heading_deg) return *start_heading_deg * kDeg;
  return std::atan2(goal.y - start.y, goal.x - start.x);
}

std::string shape_problem(const Shape& s, const Map& map) {
  switch (s.kind) {
    case ShapeKind::Circle: {
      if (!finite(s.center)) return "center: not finite";
      if (!std::isfinite(s.radius) || !(s.radius >= kMinEdgeLength))
        return "radius: must be a finite number >= " + number_text(kMinEdgeLength) + ", got " + number_text(s.radius);
      if (!inside_map(s.center, map)) return "center: outside the map";
      if (s.center.x - s.radius < 0 || s.center.x + s.radius > map.width || s.center.y - s.radius < 0 ||
          s.center.y + s.radius > map.height)
        return "radius: the circle extends outside the map";
      return {};
    }
    case ShapeKind::Rect: {
      if (!finite(s.center)) return "center: not finite";
      if (!finite(s.size) || !(s.size.x >= kMinEdgeLength) || !(s.size.y >= kMinEdgeLength))
        return "size: width and height must be finite numbers >= " + number_text(kMinEdgeLength) + ", got [" +
               number_text(s.size.x) + ", " + number_text(s.size.y) + "]";
      if (!std::isfinite(s.angle_deg)) return "angle: not finite";
      const Polygon c = s.outline();
      for (const Vec2& p : c)
        if (!inside_map(p, map)) return "size: the rectangle extends outside the map";
      return {};
    }
    case ShapeKind::Polygon: {
      const std::string p = polygon_problem(s.points);
      if (!p.empty()) return "points: " + p;
      for (std::size_t k = 0; k < s.points.size(); ++k)
        if (!inside_map(s.points[k], map)) return "points[" + std::to_string(k) + "]: outside the map";
      try {
        (void)convex_decomposition(s.points);
      } catch (const std::invalid_argument& e) {
        return std::string("points: ") + e.what();
      }
      return {};
    }
  }
  return "type: unknown shape";
}

void validate_map(const Map& m) {
  auto fail = [](const std::string& msg) { throw std::invalid_argument(msg); };
  if (!std::isfinite(m.width) || !std::isfinite(m.height) || !(m.width > 0) || !(m.height > 0))
    fail("size: width and height must be finite and > 0, got [" + number_text(m.width) + ", " + number_text(m.height) + "]");
  if (m.width > 1e5 || m.height > 1e5) fail("size: at most 100000 map units a side");
  if (!finite(m.start)) fail("start: not finite");
  if (m.start_heading_deg && !std::isfinite(*m.start_heading_deg)) fail("start[2]: heading not finite");
  if (!finite(m.goal)) fail("goal: not finite");
  if (!std::isfinite(m.start_goal_clearance) || !(m.start_goal_clearance >= 0))
    fail("start_goal_clearance: must be a finite number >= 0, got " + number_text(m.start_goal_clearance));
  if (!std::isnan(m.optimal_time) && !(std::isfinite(m.optimal_time) && m.optimal_time > 0))
    fail("optimal_time: must be a finite number > 0 (or absent), got " + number_text(m.optimal_time));
  const double c = m.start_goal_clearance;
  auto check_point = [&](Vec2 p, const char* what) {
    if (p.x < c || p.y < c || p.x > m.width - c || p.y > m.height - c)
      fail(std::string(what) + ": must be at least " + number_text(c) + " from the map edge");
  };
  check_point(m.start, "start");
  check_point(m.goal, "goal");
  for (std::size_t i = 0; i < m.obstacles.size(); ++i) {
    const std::string path = "obstacles[" + std::to_string(i) + "]";
    const std::string p = shape_problem(m.obstacles[i], m);
    if (!p.empty()) fail(path + "." + p);
    if (m.obstacles[i].distance_to(m.start) < c) fail("start: within " + number_text(c) + " of " + path);
    if (m.obstacles[i].distance_to(m.goal) < c) fail("goal: within " + number_text(c) + " of " + path);
  }
  for (std::size_t j = 0; j < m.dynamic.size(); ++j) {
    const DynamicObstacle& d = m.dynamic[j];
    const std::string path = "dynamic[" + std::to_string(j) + "]";
    const std::string p = shape_problem(d.shape, m);
    if (!p.empty()) fail(path + ".shape." + p);
    if (d.mode == MotionMode::Keyframes) {
      try {
        (void)KeyframePath(d.keyframes, d.duration);
      } catch (const std::invalid_argument& e) {
        fail(path + "." + e.what());
      }
      const Vec2 ref = d.shape.reference_point(), k0 = d.keyframes[0].p;
      if (std::abs(ref.x - k0.x) > 1e-9 * std::max(1.0, std::abs(k0.x)) ||
          std::abs(ref.y - k0.y) > 1e-9 * std::max(1.0, std::abs(k0.y)))
        fail(path + ".keyframes[0]: must be the shape's reference point (" + number_text(ref.x) + ", " +
             number_text(ref.y) + "), got (" + number_text(k0.x) + ", " + number_text(k0.y) + ")");
      for (std::size_t k = 0; k < d.keyframes.size(); ++k)
        if (!inside_map(d.keyframes[k].p, m))
          fail(path + ".keyframes[" + std::to_string(k) + "]: outside the map");
    } else if (d.mode == MotionMode::Velocity) {
      if (!finite(d.velocity)) fail(path + ".velocity: not finite");
      if (norm(d.velocity) > 1e4) fail(path + ".velocity: faster than 10000 units/s");
    } else {
      if (d.waypoints.empty()) fail(path + ".waypoints: needs at least 1 point");
      if (d.waypoints.size() > kMaxWaypoints)
        fail(path + ".waypoints: at most " + std::to_string(kMaxWaypoints) + " points, got " +
             std::to_string(d.waypoints.size()));
      for (std::size_t k = 0; k < d.waypoints.size(); ++k) {
        if (!finite(d.waypoints[k])) fail(path + ".waypoints[" + std::to_string(k) + "]: not finite");
        if (!inside_map(d.waypoints[k], m))
          fail(path + ".waypoints[" + std::to_string(k) + "]: outside the map");
      }
      if (!std::isfinite(d.speed) || d.speed < 0 || d.speed > 1e4)
        fail(path + ".speed: must be a finite number in [0, 10000], got " + number_text(d.speed));
    }
    if (d.shape.distance_to(m.start) < c) fail("start: within " + number_text(c) + " of " + path + " at t = 0");
    if (d.shape.distance_to(m.goal) < c) fail("goal: within " + number_text(c) + " of " + path + " at t = 0");
  }
}

}  // namespace iaofc::sim
