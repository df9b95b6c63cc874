#include "iaofc/sim/world.hpp"

#include "iaofc/core/number_text.hpp"
#include "iaofc/core/pi.hpp"
#include "iaofc/sim/flat_tree.hpp"
#include "iaofc/sim/free_space.hpp"

#include <box2d/box2d.h>
#include <box2d/b2_distance.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace iaofc::sim {
using core::number_text;
namespace {

using core::kDeg;
using detail::FlatTree;
using detail::kBoundaryTag;

bool finite(Vec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); }

struct ClosestRay : b2RayCastCallback {
  float fraction = 1.0f;
  std::uintptr_t tag = 0;
  bool hit = false;
  float ReportFixture(b2Fixture* f, const b2Vec2&, const b2Vec2&, float frac) override {
    hit = true;
    fraction = frac;
    tag = f->GetUserData().pointer;
    return frac;  // clip: only closer hits from now on
  }
};

struct CollectFixtures : b2QueryCallback {
  std::vector<b2Fixture*>* out = nullptr;
  bool ReportFixture(b2Fixture* f) override {
    if (f->GetUserData().pointer != kBoundaryTag) out->push_back(f);
    return true;
  }
};

// Convex Box2D polygon from map-unit points, relative to `origin`, without skin radius
// (there are no dynamic bodies, so the skin would only blur distances and overlaps).
b2PolygonShape make_polygon(const Polygon& piece, Vec2 origin, double scale) {
  b2Vec2 v[kMaxPieceVertices];
  for (std::size_t k = 0; k < piece.size(); ++k)
    v[k].Set(static_cast<float>((piece[k].x - origin.x) * scale), static_cast<float>((piece[k].y - origin.y) * scale));
  b2PolygonShape s;
  s.Set(v, static_cast<int32>(piece.size()));
  s.m_radius = 0.0f;
  return s;
}

// One convex piece of an obstacle in map units (double precision), for the exact
// disc-overlap test of the collision sweep. b2TestOverlap would do, but it goes through
// b2Distance, which bumps global counters on every call: with several threads those shared
// cache lines cost more than the test itself.
struct Piece {
  int obstacle = kNoObstacle;
  bool is_circle = false;
  Vec2 center;
  double radius = 0.0;
  Polygon poly;     // counter-clockwise
  Polygon normals;  // outward unit normal of edge k (poly[k] -> poly[k + 1])
};

Piece circle_piece(int obstacle, Vec2 c, double r) {
  Piece p;
  p.obstacle = obstacle;
  p.is_circle = true;
  p.center = c;
  p.radius = r;
  return p;
}

Piece polygon_piece(int obstacle, const Polygon& ccw, Vec2 origin) {
  Piece p;
  p.obstacle = obstacle;
  for (const Vec2& v : ccw) p.poly.push_back(v - origin);
  const std::size_t n = p.poly.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 e = p.poly[(k + 1) % n] - p.poly[k];
    const double l = norm(e);
    p.normals.push_back({e.y / l, -e.x / l});
  }
  return p;
}

// Does the open disc (c, r) overlap the piece? (c in the piece's frame.)
bool disc_overlaps(const Piece& p, Vec2 c, double r) {
  if (p.is_circle) {
    const Vec2 d = c - p.center;
    const double rr = r + p.radius;
    return dot(d, d) < rr * rr;
  }
  const std::size_t n = p.poly.size();
  bool inside = true;
  for (std::size_t k = 0; k < n; ++k) {
    const double s = dot(c - p.poly[k], p.normals[k]);
    if (s >= r) return false;  // this edge's line separates them
    if (s > 0) inside = false;
  }
  if (inside) return true;
  for (std::size_t k = 0; k < n; ++k)
    if (point_segment_distance(c, p.poly[k], p.poly[(k + 1) % n]) < r) return true;
  return false;
}

}  // namespace

struct World::Impl {
  Map map;
  double scale = 0.1;
  double time = 0.0;
  double time_offset = 0.0;  // the world's time at t = 0 (an episode's phase)
  std::unique_ptr<b2World> world;
  // Moving obstacles: shapes relative to their reference point, plus the current transform.
  struct Moving {
    std::vector<b2PolygonShape> polygons;
    bool is_circle = false;
    b2CircleShape circle;
    Vec2 ref;
    double angle = 0.0;
    double max_speed = 0.0;  // units/s, bound for the sweep's sub-steps
    std::vector<Piece> pieces;  // relative to the reference point
    Motion motion;
    b2Transform xf;
    Vec2 pos;
  };
  std::vector<Moving> moving;
  std::vector<Piece> pieces;  // static pieces; fixture user data = index + 1
  LaserScene laser;
  struct Plan {
    double clearance, resolution, inflation, inflation_weight;
    std::unique_ptr<GuidancePath> path;
  };
  mutable std::vector<Plan> plans;
  mutable std::vector<b2Fixture*> candidates;
  mutable CollectFixtures collector;
  FlatTree tree;               // the static broad-phase tree, flat (built last)
  bool box2d_queries = false;  // set_box2d_queries: Box2D's own walks (the reference)

  // Every static non-boundary fixture whose fat AABB overlaps box, in Box2D's order.
  void query(const b2AABB& box) const {
    candidates.clear();
    if (box2d_queries) world->QueryAABB(&collector, box);
    else tree.query(box, candidates);
  }

  b2Vec2 to_b2(Vec2 p) const {
    return {static_cast<float>(p.x * scale), static_cast<float>(p.y * scale)};
  }

  void add_shape_fixtures(b2Body* body, const Shape& s, int obstacle) {
    b2FixtureDef fd;
    if (s.kind == ShapeKind::Circle) {
      b2CircleShape c;
      c.m_p = to_b2(s.center);
      c.m_radius = static_cast<float>(s.radius * scale);
      fd.shape = &c;
      pieces.push_back(circle_piece(obstacle, s.center, s.radius));
      fd.userData.pointer = pieces.size();
      body->CreateFixture(&fd);
      return;
    }
    const std::vector<Polygon> convex =
        s.kind == ShapeKind::Rect ? std::vector<Polygon>{normalized_polygon(s.outline())} : convex_decomposition(s.points);
    for (const Polygon& piece : convex) {
      b2PolygonShape p = make_polygon(piece, {0, 0}, scale);
      fd.shape = &p;
      pieces.push_back(polygon_piece(obstacle, piece, {0, 0}));
      fd.userData.pointer = pieces.size();
      body->CreateFixture(&fd);
    }
  }

  const Piece& piece_of(b2Fixture* f) const { return pieces[f->GetUserData().pointer - 1]; }

  // Is the disc (c, r) overlapping a static candidate or a moving obstacle (at its current
  // transform)?
  bool overlaps(Vec2 c, double r, bool with_static) const {
    if (with_static)
      for (b2Fixture* f : candidates)
        if (disc_overlaps(piece_of(f), c, r)) return true;
    for (const Moving& m : moving) {
      const Vec2 rel = c - m.pos;
      for (const Piece& p : m.pieces)
        if (disc_overlaps(p, rel, r)) return true;
    }
    return false;
  }

  // Is any of the placed boxes overlapping a static candidate or a moving obstacle?
  bool boxes_overlap(const PlacedBox* boxes, int n, const Pose& q, double sin_t, double cos_t,
                     const Footprint& fp) const {
    for (b2Fixture* f : candidates) {
      const Piece& p = piece_of(f);
      for (int k = 0; k < n; ++k)
        if (p.is_circle ? box_overlaps_circle(boxes[k], p.center, p.radius)
                        : box_overlaps_convex(boxes[k], p.poly.data(), p.normals.data(), static_cast<int>(p.poly.size())))
          return true;
    }
    for (const Moving& m : moving) {
      for (int k = 0; k < n; ++k) {
        // The box in the obstacle's frame (its pieces are relative to its reference point).
        const PlacedBox b = place_box(fp.boxes[static_cast<std::size_t>(k)], q.x - m.pos.x, q.y - m.pos.y, sin_t, cos_t);
        for (const Piece& p : m.pieces)
          if (p.is_circle ? box_overlaps_circle(b, p.center, p.radius)
                          : box_overlaps_convex(b, p.poly.data(), p.normals.data(), static_cast<int>(p.poly.size())))
            return true;
      }
    }
    return false;
  }

  // The footprint's boxes at q; true if one leaves the map, else whether one overlaps.
  bool body_hits(const Pose& q, double sin_t, double cos_t, const Footprint& fp) const {
    PlacedBox boxes[kMaxBodyBoxes];
    for (int k = 0; k < fp.count; ++k) {
      boxes[k] = place_box(fp.boxes[static_cast<std::size_t>(k)], q.x, q.y, sin_t, cos_t);
      if (box_leaves(boxes[k], map.width, map.height)) return true;
    }
    return boxes_overlap(boxes, fp.count, q, sin_t, cos_t, fp);
  }

  // The static candidates a body of circumradius r can touch within `reach` of c.
  void query_around(Vec2 c, double reach) const {
    b2AABB box;
    box.lowerBound = to_b2({c.x - reach, c.y - reach});
    box.upperBound = to_b2({c.x + reach, c.y + reach});
    query(box);
  }

  void place_moving(double t) {
    for (std::size_t j = 0; j < moving.size(); ++j) {
      Moving& m = moving[j];
      m.pos = m.ref + m.motion.displacement(time_offset + t);
      m.xf.Set(to_b2(m.pos), 0.0f);
    }
  }
};

double default_world_scale(const Map& map) {
  const double side = std::max(map.width, map.height);
  if (!(side < 500.0)) return 0.1;  // also NaN: validate_map refuses it next
  return std::min(10.0, 50.0 / side);
}

World::World(const Map& map, double scale) : impl_(std::make_unique<Impl>()) {
  if (scale == 0.0) scale = default_world_scale(map);
  if (!std::isfinite(scale) || !(scale >= 1e-3 && scale <= 10.0))
    throw std::invalid_argument("scale: must be in [0.001, 10], got " + std::to_string(scale));
  validate_map(map);
  Impl& w = *impl_;
  w.map = map;
  w.scale = scale;
  w.laser = LaserScene::from_map(map);
  w.world = std::make_unique<b2World>(b2Vec2(0.0f, 0.0f));
  w.candidates.reserve(64);
  w.collector.out = &w.candidates;

  b2BodyDef bd;
  bd.type = b2_staticBody;
  b2Body* statics = w.world->CreateBody(&bd);
  for (std::size_t i = 0; i < map.obstacles.size(); ++i) w.add_shape_fixtures(statics, map.obstacles[i], static_cast<int>(i));

  b2Body* boundary = w.world->CreateBody(&bd);
  const b2Vec2 corners[4] = {w.to_b2({0, 0}), w.to_b2({map.width, 0}), w.to_b2({map.width, map.height}),
                             w.to_b2({0, map.height})};
  b2ChainShape chain;
  chain.CreateLoop(corners, 4);
  b2FixtureDef fd;
  fd.shape = &chain;
  fd.userData.pointer = kBoundaryTag;
  boundary->CreateFixture(&fd);

  for (std::size_t j = 0; j < map.dynamic.size(); ++j) {
    const DynamicObstacle& d = map.dynamic[j];
    const int id = kDynamicIdBase + static_cast<int>(j);
    Impl::Moving m;
    m.ref = d.shape.reference_point();
    m.motion = Motion(d);
    m.max_speed = m.motion.max_speed();
    if (d.shape.kind == ShapeKind::Circle) {
      m.is_circle = true;
      m.circle.m_p.SetZero();
      m.circle.m_radius = static_cast<float>(d.shape.radius * scale);
      m.pieces.push_back(circle_piece(id, {0, 0}, d.shape.radius));
    } else {
      const std::vector<Polygon> pieces = d.shape.kind == ShapeKind::Rect
                                              ? std::vector<Polygon>{normalized_polygon(d.shape.outline())}
                                              : convex_decomposition(d.shape.points);
      for (const Polygon& piece : pieces) {
        m.polygons.push_back(make_polygon(piece, m.ref, scale));
        m.pieces.push_back(polygon_piece(id, piece, m.ref));
      }
      if (d.shape.kind == ShapeKind::Rect) m.angle = d.shape.angle_deg * kDeg;
    }
    w.moving.push_back(std::move(m));
  }
  w.tree.build(*w.world);
  set_time(0.0);
}

void World::set_box2d_queries(bool on) { impl_->box2d_queries = on; }

World::~World() = default;

const Map& World::map() const { return impl_->map; }
double World::scale() const { return impl_->scale; }
const LaserScene& World::laser_scene() const { return impl_->laser; }

const GuidancePath& World::guidance_path(double clearance, double resolution, double inflation,
                                         double inflation_weight) const {
  for (const Impl::Plan& p : impl_->plans)
    if (p.clearance == clearance && p.resolution == resolution && p.inflation == inflation &&
        p.inflation_weight == inflation_weight)
      return *p.path;
  const FreeSpacePath fp = shortest_free_path(impl_->map, clearance, resolution, inflation, inflation_weight);
  if (!fp.exists)
    throw std::invalid_argument("guidance='path': no path from start to goal on map '" + impl_->map.name +
                                "' keeping " + number_text(clearance) +
                                " (radius + path_margin) from every static obstacle and edge at resolution " +
                                number_text(resolution) + "; lower path_margin or use guidance='goal'");
  impl_->plans.push_back(
      {clearance, resolution, inflation, inflation_weight, std::make_unique<GuidancePath>(fp.points)});
  return *impl_->plans.back().path;
}
double World::time() const { return impl_->time; }
std::size_t World::num_dynamic() const { return impl_->moving.size(); }

void World::set_time_offset(double offset) {
  if (!std::isfinite(offset)) throw std::invalid_argument("phase: not finite");
  impl_->time_offset = offset;
  impl_->place_moving(impl_->time);
}
double World::time_offset() const { return impl_->time_offset; }

void World::set_time(double t) {
  impl_->time = t;
  impl_->place_moving(t);
}

Pose World::dynamic_pose(std::size_t j) const {
  const Impl::Moving& m = impl_->moving.at(j);
  return {m.pos.x, m.pos.y, m.angle};
}

RayHit World::cast_ray(Vec2 from, double angle, double range) const {
  if (!std::isfinite(angle))
    throw std::invalid_argument("cast_ray: from, angle and range must be finite, range > 0");
  return cast_ray(from, angle, std::cos(angle), std::sin(angle), range);
}

RayHit World::cast_ray(Vec2 from, double angle, double c, double s, double range) const {
  const Impl& w = *impl_;
  if (!finite(from) || !std::isfinite(angle) || !std::isfinite(range) || !(range > 0))
    throw std::invalid_argument("cast_ray: from, angle and range must be finite, range > 0");
  RayHit hit{range, kNoObstacle};
  // Only the part of the ray inside the map can hit anything: clip [0, range] to the map
  // grown by its own size on every side, so that Box2D never gets a segment whose float
  // coordinates overflow (its ray casts assert on the NaNs that follow). A ray from inside the
  // map no longer than the map's larger side is never clipped, so results do not change.
  const double margin = std::max(w.map.width, w.map.height);
  double s0 = 0.0, s1 = range;
  auto clip = [&](double p, double d, double lo, double hi) {
    if (d == 0.0) {
      if (p < lo || p > hi) s1 = -1.0;
      return;
    }
    double a = (lo - p) / d, b = (hi - p) / d;
    if (a > b) std::swap(a, b);
    s0 = std::max(s0, a);
    s1 = std::min(s1, b);
  };
  clip(from.x, c, -margin, w.map.width + margin);
  clip(from.y, s, -margin, w.map.height + margin);
  if (!(s1 > s0)) return hit;  // the ray never enters the map
  const Vec2 a{from.x + s0 * c, from.y + s0 * s}, to{from.x + s1 * c, from.y + s1 * s};
  const b2Vec2 p1 = w.to_b2(a), p2 = w.to_b2(to);
  float best = 1.0f;
  if ((p2 - p1).LengthSquared() > 0.0f) {
    std::uintptr_t tag = 0;
    bool found = false;
    if (w.box2d_queries) {
      ClosestRay cb;
      w.world->RayCast(&cb, p1, p2);
      found = cb.hit;
      best = cb.fraction;
      tag = cb.tag;
    } else if (b2Fixture* f = w.tree.ray_cast(p1, p2, &best)) {
      found = true;
      tag = f->GetUserData().pointer;
    }
    if (found) hit.obstacle = tag == kBoundaryTag ? kBoundaryId : w.pieces[tag - 1].obstacle;
  }
  b2RayCastInput in;
  in.p1 = p1;
  in.p2 = p2;
  for (std::size_t j = 0; j < w.moving.size(); ++j) {
    const Impl::Moving& m = w.moving[j];
    in.maxFraction = best;
    b2RayCastOutput out;
    auto try_shape = [&](const b2Shape& s) {
      if (s.RayCast(&out, in, m.xf, 0) && out.fraction < best) {
        best = out.fraction;
        in.maxFraction = best;
        hit.obstacle = kDynamicIdBase + static_cast<int>(j);
      }
    };
    if (m.is_circle) try_shape(m.circle);
    else for (const b2PolygonShape& p : m.polygons) try_shape(p);
  }
  if (hit.obstacle != kNoObstacle) hit.distance = s0 + static_cast<double>(best) * (s1 - s0);
  return hit;
}

namespace {
// sin and cos of a as one call: what GCC makes of std::cos(a) and std::sin(a) side by side
// (glibc's sincos), which it no longer did in the branch below, so the same bits as before.
inline void sin_cos(double a, double* s, double* c) {
#if defined(__GLIBC__) && defined(_GNU_SOURCE)
  ::sincos(a, s, c);
#else
  *c = std::cos(a);
  *s = std::sin(a);
#endif
}
}  // namespace

RayReadings World::sense(const Pose& q, const RobotConfig& robot) const { return sense(q, robot, nullptr); }

RayReadings World::sense(const Pose& q, const RobotConfig& robot, HeadingTrig* trig) const {
  RayReadings r;
  const double side = robot.ray_angle_deg * kDeg;
  const double offsets[kNumRays] = {side, 0.0, -side};
  for (int i = 0; i < kNumRays; ++i) {
    const double a = q.theta + offsets[i];
    double c, s;
    if (trig && trig->of(a)) {  // the front ray (a = q.theta + 0.0 has q.theta's bits unless -0)
      c = trig->cos;
      s = trig->sin;
    } else {
      sin_cos(a, &s, &c);
      if (trig && i == kRayFront && HeadingTrig{true, q.theta}.of(a)) *trig = HeadingTrig{true, a, s, c};
    }
    const Vec2 rim{q.x + robot.radius * c, q.y + robot.radius * s};
    const RayHit h = cast_ray(rim, a, c, s, robot.ray_range);
    r.obstacle[i] = h.obstacle;
    r.range[i] = h.obstacle == kNoObstacle ? 1.0 : std::clamp(h.distance / robot.ray_range, 0.0, 1.0);
  }
  return r;
}

bool World::disc_collides(Vec2 c, double r) const {
  const Impl& w = *impl_;
  if (c.x - r < 0 || c.y - r < 0 || c.x + r > w.map.width || c.y + r > w.map.height) return true;
  b2AABB box;
  box.lowerBound = w.to_b2({c.x - r, c.y - r});
  box.upperBound = w.to_b2({c.x + r, c.y + r});
  w.query(box);
  return w.overlaps(c, r, true);
}

bool World::body_collides(const Pose& q, const RobotConfig& robot) const {
  if (robot.footprint.is_disc()) return disc_collides({q.x, q.y}, robot.radius);
  const Impl& w = *impl_;
  w.query_around({q.x, q.y}, robot.footprint.circumradius());
  return w.body_hits(q, std::sin(q.theta), std::cos(q.theta), robot.footprint);
}

double World::sweep_collides(const Pose& q, double v, double omega, const RobotConfig& robot,
                             double substep_fraction, Pose* end, HeadingTrig* trig, double vy) const {
  Impl& w = *impl_;
  if (!robot.footprint.is_disc()) return sweep_boxes(q, v, omega, robot, substep_fraction, end, trig, vy);
  const double r = robot.radius, dt = robot.dt;
  const double travel = (vy == 0.0 ? std::abs(v) : std::hypot(v, vy)) * dt;
  double obstacle_travel = 0.0;
  for (const Impl::Moving& m : w.moving) obstacle_travel = std::max(obstacle_travel, m.max_speed * dt);
  const double step_len = std::max(1e-6, substep_fraction * r);
  // Bounded by validate_options(options, map) to kMaxSubsteps; clamped here too so that a
  // direct call with absurd values cannot overflow the int.
  const int n = static_cast<int>(std::clamp(std::ceil((travel + obstacle_travel) / step_len), 1.0, 1e9));
  // Every static fixture the disc can touch during the period.
  b2AABB box;
  box.lowerBound = w.to_b2({q.x - r - travel, q.y - r - travel});
  box.upperBound = w.to_b2({q.x + r + travel, q.y + r + travel});
  w.query(box);
  const double t0 = w.time;
  // sin and cos of the start heading once for all the sub-steps' arcs.
  double sin_q, cos_q;
  if (trig && trig->of(q.theta)) {
    sin_q = trig->sin;
    cos_q = trig->cos;
  } else {
    sin_q = std::sin(q.theta);
    cos_q = std::cos(q.theta);
  }
  HeadingTrig last;  // of the last sub-step's pose
  double hit = -1.0;
  Pose p = q;
  for (int k = 1; k <= n && hit < 0; ++k) {
    const double s = static_cast<double>(k) / n;
    p = integrate_planar(q, sin_q, cos_q, v, vy, omega, s * dt, &last);
    if (p.x - r < 0 || p.y - r < 0 || p.x + r > w.map.width || p.y + r > w.map.height) {
      hit = s;
      break;
    }
    if (!w.moving.empty()) w.place_moving(t0 + s * dt);
    if (w.overlaps({p.x, p.y}, r, true)) hit = s;
  }
  if (!w.moving.empty()) w.place_moving(t0);
  // The loop ends at its last sub-step (s = n / n = 1 exactly) when nothing is hit.
  if (end) *end = p;
  if (trig) *trig = last;
  return hit;
}

// A footprint of boxes: the disc's sweep with the heading and the body's farthest point.
double World::sweep_boxes(const Pose& q, double v, double omega, const RobotConfig& robot, double substep_fraction,
                          Pose* end, HeadingTrig* trig, double vy) const {
  Impl& w = *impl_;
  const Footprint& fp = robot.footprint;
  const double dt = robot.dt, rc = fp.circumradius();
  const double travel = (vy == 0.0 ? std::abs(v) : std::hypot(v, vy)) * dt;
  double obstacle_travel = 0.0;
  for (const Impl::Moving& m : w.moving) obstacle_travel = std::max(obstacle_travel, m.max_speed * dt);
  // Any body point moves at most |v| + |omega| rc per second (rotation about the centre).
  const double point_travel = travel + std::abs(omega) * dt * rc;
  const double step_len = std::max(1e-6, substep_fraction * robot.radius);
  const int n = static_cast<int>(std::clamp(std::ceil((point_travel + obstacle_travel) / step_len), 1.0, 1e9));
  w.query_around({q.x, q.y}, rc + travel);
  const double t0 = w.time;
  const double sin_q = std::sin(q.theta), cos_q = std::cos(q.theta);
  HeadingTrig last;
  double hit = -1.0;
  Pose p = q;
  for (int k = 1; k <= n && hit < 0; ++k) {
    const double s = static_cast<double>(k) / n;
    p = integrate_planar(q, sin_q, cos_q, v, vy, omega, s * dt, &last);
    if (!w.moving.empty()) w.place_moving(t0 + s * dt);
    const double sn = last.valid ? last.sin : std::sin(p.theta), cs = last.valid ? last.cos : std::cos(p.theta);
    if (w.body_hits(p, sn, cs, fp)) hit = s;
  }
  if (!w.moving.empty()) w.place_moving(t0);
  if (end) *end = p;
  if (trig) *trig = last;
  return hit;
}

double World::clearance(Vec2 c, double r) const { return clearance(c, r, nullptr); }

namespace {
// |a - b| within an ulp (std::hypot is exact but slower; the bound it feeds has a margin).
double moved(Vec2 a, Vec2 b) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  return std::sqrt(dx * dx + dy * dy);
}
}  // namespace

double World::clearance(Vec2 c, double r, ClearanceHint* hint) const {
  const Impl& w = *impl_;
  const double edge = std::min(std::min(c.x, w.map.width - c.x), std::min(c.y, w.map.height - c.y)) - r;
  double best = edge;
  b2CircleShape disc;
  disc.m_radius = static_cast<float>(r * w.scale);
  b2DistanceInput in;
  in.transformA.Set(w.to_b2(c), 0.0f);
  in.useRadii = true;
  in.proxyA.Set(&disc, 0);
  auto distance_to = [&](const b2Shape* s, const b2Transform& xf) {
    in.proxyB.Set(s, 0);
    in.transformB = xf;
    b2SimplexCache cache;
    cache.count = 0;
    b2DistanceOutput out;
    b2Distance(&out, &cache, &in);
    return static_cast<double>(out.distance) / w.scale;
  };
  // Two shortcuts that leave the minimum unchanged: a fixture found by the previous, smaller
  // box was measured then (its AABB overlaps that box), and a fixture whose AABB is farther
  // than the best distance so far (by a margin far above float rounding: b2Distance measures
  // between points on the two shapes, so it never reads much less than the true distance,
  // and the AABB holds the shape) cannot be the nearest.
  const double margin = 1e-3 / w.scale;  // 0.001 Box2D units; rounding is ~1e-5 at 50 units
  const b2Vec2 cb = w.to_b2(c);
  // Measures the candidates of the last query that can still be the nearest (bound: below
  // which the nearest is known to be).
  auto measure = [&](const b2AABB* prev, double bound) {
    for (b2Fixture* f : w.candidates) {
      const b2AABB& fa = f->GetAABB(0);  // polygons and circles have one child
      if (prev && b2TestOverlap(*prev, fa)) continue;
      const double dx = std::max({0.0, static_cast<double>(fa.lowerBound.x) - cb.x, cb.x - static_cast<double>(fa.upperBound.x)});
      const double dy = std::max({0.0, static_cast<double>(fa.lowerBound.y) - cb.y, cb.y - static_cast<double>(fa.upperBound.y)});
      if (std::sqrt(dx * dx + dy * dy) / w.scale - r > std::min(best, bound) + margin) continue;
      best = std::min(best, distance_to(f->GetShape(), f->GetBody()->GetTransform()));
    }
  };
  // The warm start. The static part now is at most u = the last one + the distance moved (the
  // true distance is 1-Lipschitz in the centre; b2Distance's float error, ~1e-5 Box2D units, is
  // far below the margins added), and at most the edge distance. Every fixture whose b2Distance
  // can be below u has its fat AABB (0.1 Box2D units larger than the shape) in the box of
  // half-size r + u, and one whose AABB is farther than u cannot be the nearest: the minimum
  // over the fixtures measured is the minimum over all of them, as the expanding search's is
  // (the same b2Distance values), so it is the same value.
  const double u = hint && hint->valid && hint->radius == r
                       ? std::min(edge, hint->static_clearance + moved(c, hint->center) + 2.0 * margin)
                       : HUGE_VAL;
  if (u < 0.0 && edge < 0.0) {
    // The disc leaves the map: every obstacle's distance is >= 0, so the edge is the minimum.
  } else if (u >= 0.0 && u < HUGE_VAL) {
    const double half = r + u + margin;
    b2AABB box;
    box.lowerBound = w.to_b2({c.x - half, c.y - half});
    box.upperBound = w.to_b2({c.x + half, c.y + half});
    w.query(box);
    measure(nullptr, u);
  } else {
    // Expanding box search: an obstacle within d of the rim lies in the box of half-size r + d,
    // so the search stops once the best distance found fits in the box. (The first box's size
    // only sets where the search starts: 16 units on the paper's 500 map.)
    b2AABB prev;
    bool have_prev = false;
    for (double half = r + 16.0 * std::min(1.0, std::max(w.map.width, w.map.height) / 500.0);; half *= 2.0) {
      b2AABB box;
      box.lowerBound = w.to_b2({c.x - half, c.y - half});
      box.upperBound = w.to_b2({c.x + half, c.y + half});
      w.query(box);
      measure(have_prev ? &prev : nullptr, HUGE_VAL);
      if (best <= half - r || half - r >= edge) break;
      prev = box;
      have_prev = true;
    }
  }
  if (hint) *hint = ClearanceHint{std::isfinite(best), c, r, best};
  // The moving obstacles at their current transforms, with the same shortcut as the static
  // fixtures: a shape whose AABB is farther than the best distance so far cannot be nearer.
  auto moving_distance = [&](const b2Shape& s, const b2Transform& xf) {
    b2AABB fa;
    s.ComputeAABB(&fa, xf, 0);
    const double dx = std::max({0.0, static_cast<double>(fa.lowerBound.x) - cb.x, cb.x - static_cast<double>(fa.upperBound.x)});
    const double dy = std::max({0.0, static_cast<double>(fa.lowerBound.y) - cb.y, cb.y - static_cast<double>(fa.upperBound.y)});
    if (std::sqrt(dx * dx + dy * dy) / w.scale - r > best + margin) return;
    best = std::min(best, distance_to(&s, xf));
  };
  for (const Impl::Moving& m : w.moving) {
    if (m.is_circle) moving_distance(m.circle, m.xf);
    else for (const b2PolygonShape& p : m.polygons) moving_distance(p, m.xf);
  }
  return best;
}

}  // namespace iaofc::sim
