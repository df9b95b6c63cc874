#include "iaofc/sim/geometry.hpp"

#include <algorithm>
#include <stdexcept>

namespace iaofc::sim {
namespace {

// Turn at b along a -> b -> c is "straight" when the cross product is tiny relative to
// the edge lengths (scale-free tolerance).
bool is_straight(Vec2 a, Vec2 b, Vec2 c) {
  const Vec2 e1 = b - a, e2 = c - b;
  return std::abs(cross(e1, e2)) <= 1e-12 * norm(e1) * norm(e2);
}

double orient(Vec2 a, Vec2 b, Vec2 c) { return cross(b - a, c - a); }

bool on_segment(Vec2 p, Vec2 a, Vec2 b) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

// Point inside or on the boundary of the counter-clockwise triangle abc.
bool in_triangle(Vec2 p, Vec2 a, Vec2 b, Vec2 c) {
  return orient(a, b, p) >= 0 && orient(b, c, p) >= 0 && orient(c, a, p) >= 0;
}

Polygon without_straight_vertices(Polygon p) {
  bool changed = true;
  while (changed && p.size() >= 3) {
    changed = false;
    for (std::size_t i = 0; i < p.size() && p.size() >= 3; ++i) {
      const std::size_t n = p.size();
      const Vec2 a = p[(i + n - 1) % n], b = p[i], c = p[(i + 1) % n];
      if (is_straight(a, b, c) && dot(b - a, c - b) > 0) {
        p.erase(p.begin() + static_cast<long>(i));
        changed = true;
      }
    }
  }
  return p;
}

std::vector<Polygon> ear_clip(const Polygon& ccw) {
  std::vector<Polygon> tris;
  Polygon rest = ccw;
  while (rest.size() > 3) {
    const std::size_t n = rest.size();
    bool clipped = false;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 a = rest[(i + n - 1) % n], b = rest[i], c = rest[(i + 1) % n];
      if (is_straight(a, b, c)) {  // zero-area corner: drop it, no triangle
        rest.erase(rest.begin() + static_cast<long>(i));
        clipped = true;
        break;
      }
      if (cross(b - a, c - b) <= 0) continue;  // reflex
      bool ear = true;
      for (std::size_t k = 0; k < n && ear; ++k) {
        const Vec2 p = rest[k];
        if (p == a || p == b || p == c) continue;
        if (in_triangle(p, a, b, c)) ear = false;
      }
      if (!ear) continue;
      tris.push_back({a, b, c});
      rest.erase(rest.begin() + static_cast<long>(i));
      clipped = true;
      break;
    }
    if (!clipped) throw std::invalid_argument("polygon could not be triangulated (numerically degenerate)");
  }
  if (rest.size() == 3 && !is_straight(rest[0], rest[1], rest[2])) tris.push_back(rest);
  return tris;
}

// Merge pieces a and b across their shared edge (a[i] -> a[i+1]) == (b[j+1] -> b[j]).
Polygon merge_across(const Polygon& a, std::size_t i, const Polygon& b, std::size_t j) {
  Polygon m;
  const std::size_t na = a.size(), nb = b.size();
  for (std::size_t k = 0; k < na; ++k) m.push_back(a[(i + 1 + k) % na]);  // q ... p
  for (std::size_t k = 2; k < nb; ++k) m.push_back(b[(j + k) % nb]);      // after p, before q
  return m;
}

}  // namespace

double signed_area(const Polygon& p) {
  double s = 0.0;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) s += cross(p[i], p[(i + 1) % n]);
  return 0.5 * s;
}

Vec2 centroid(const Polygon& p) {
  const std::size_t n = p.size();
  Vec2 o = p.empty() ? Vec2{} : p[0];  // shift for accuracy
  double a = 0.0, cx = 0.0, cy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 u = p[i] - o, v = p[(i + 1) % n] - o;
    const double c = cross(u, v);
    a += c;
    cx += (u.x + v.x) * c;
    cy += (u.y + v.y) * c;
  }
  if (a == 0.0) return o;
  return {o.x + cx / (3.0 * a), o.y + cy / (3.0 * a)};
}

bool is_convex_ccw(const Polygon& p) {
  const std::size_t n = p.size();
  if (n < 3) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = p[i], b = p[(i + 1) % n], c = p[(i + 2) % n];
    if (!is_straight(a, b, c) && cross(b - a, c - b) < 0) return false;
  }
  return signed_area(p) > 0;
}

bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const double d1 = orient(c, d, a), d2 = orient(c, d, b), d3 = orient(a, b, c), d4 = orient(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  if (d1 == 0 && on_segment(a, c, d)) return true;
  if (d2 == 0 && on_segment(b, c, d)) return true;
  if (d3 == 0 && on_segment(c, a, b)) return true;
  if (d4 == 0 && on_segment(d, a, b)) return true;
  return false;
}

double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double l2 = dot(ab, ab);
  double t = l2 > 0 ? dot(p - a, ab) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return norm(p - (a + t * ab));
}

bool point_in_polygon(Vec2 p, const Polygon& poly) {
  bool inside = false;
  const std::size_t n = poly.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 a = poly[i], b = poly[j];
    if ((a.y > p.y) != (b.y > p.y)) {
      const double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (p.x < x) inside = !inside;
    }
  }
  return inside;
}

double point_polygon_distance(Vec2 p, const Polygon& poly) {
  if (point_in_polygon(p, poly)) return 0.0;
  double d = INFINITY;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) d = std::min(d, point_segment_distance(p, poly[i], poly[(i + 1) % n]));
  return d;
}

std::string polygon_problem(const Polygon& p) {
  const std::size_t n = p.size();
  if (n < 3) return "needs at least 3 points, got " + std::to_string(n);
  if (n > kMaxPolygonPoints)
    return "has " + std::to_string(n) + " points, at most " + std::to_string(kMaxPolygonPoints) + " are allowed";
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(p[i].x) || !std::isfinite(p[i].y))
      return "point " + std::to_string(i) + " is not finite";
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    if (norm(p[j] - p[i]) < kMinEdgeLength)
      return "points " + std::to_string(i) + " and " + std::to_string(j) + " are closer than " +
             std::to_string(kMinEdgeLength).substr(0, 4);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = p[(i + n - 1) % n], b = p[i], c = p[(i + 1) % n];
    if (is_straight(a, b, c) && dot(b - a, c - b) < 0)
      return "self-intersecting (the boundary folds back at point " + std::to_string(i) + ")";
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      if (segments_intersect(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n]))
        return "self-intersecting (edges " + std::to_string(i) + " and " + std::to_string(j) + ")";
    }
  }
  if (std::abs(signed_area(p)) < kMinPieceArea) return "zero area";
  return {};
}

Polygon normalized_polygon(const Polygon& p) {
  Polygon q = p;
  if (signed_area(q) < 0) std::reverse(q.begin(), q.end());
  return without_straight_vertices(std::move(q));
}

std::vector<Polygon> convex_decomposition(const Polygon& p, int max_vertices) {
  if (max_vertices < 3) throw std::invalid_argument("max_vertices must be >= 3");
  const std::string problem = polygon_problem(p);
  if (!problem.empty()) throw std::invalid_argument(problem);
  const Polygon ccw = normalized_polygon(p);
  std::vector<Polygon> pieces;
  if (static_cast<int>(ccw.size()) <= max_vertices && is_convex_ccw(ccw)) {
    pieces.push_back(ccw);
  } else {
    pieces = ear_clip(ccw);
    // Hertel-Mehlhorn: drop a diagonal whenever the two pieces it separates merge into a
    // convex polygon that is still small enough.
    bool merged_any = true;
    while (merged_any) {
      merged_any = false;
      for (std::size_t a = 0; a < pieces.size() && !merged_any; ++a) {
        const Polygon& pa = pieces[a];
        for (std::size_t i = 0; i < pa.size() && !merged_any; ++i) {
          const Vec2 s = pa[i], t = pa[(i + 1) % pa.size()];
          for (std::size_t b = 0; b < pieces.size() && !merged_any; ++b) {
            if (b == a) continue;
            const Polygon& pb = pieces[b];
            for (std::size_t j = 0; j < pb.size(); ++j) {
              if (!(pb[j] == t && pb[(j + 1) % pb.size()] == s)) continue;
              Polygon m = without_straight_vertices(merge_across(pa, i, pb, j));
              if (static_cast<int>(m.size()) <= max_vertices && is_convex_ccw(m)) {
                pieces[a] = std::move(m);
                pieces.erase(pieces.begin() + static_cast<long>(b));
                merged_any = true;
              }
              break;
            }
          }
        }
      }
    }
  }
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const Polygon& q = pieces[k];
    const double a = signed_area(q);
    bool ok = q.size() >= 3 && static_cast<int>(q.size()) <= max_vertices && a >= kMinPieceArea;
    double diameter = 0.0;
    for (std::size_t i = 0; ok && i < q.size(); ++i)
      for (std::size_t j = i + 1; ok && j < q.size(); ++j) {
        const double d = norm(q[i] - q[j]);
        diameter = std::max(diameter, d);
        if (d < kMinEdgeLength) ok = false;
      }
    // A convex piece of width w fits in w x diameter, so area / diameter bounds its width
    // from below: slivers thinner than kMinEdgeLength would collapse in Box2D's float hull.
    if (ok && a / diameter < kMinEdgeLength) ok = false;
    if (!ok)
      throw std::invalid_argument("too thin to split into convex pieces (piece " + std::to_string(k) +
                                  " would be degenerate; a finely sampled curve needs fewer vertices, "
                                  "or use a circle)");
  }
  return pieces;
}

Polygon rect_corners(Vec2 c, double w, double h, double angle_rad) {
  const double cs = std::cos(angle_rad), sn = std::sin(angle_rad);
  const double hx = 0.5 * w, hy = 0.5 * h;
  Polygon out;
  const double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
  for (int k = 0; k < 4; ++k) {
    const double lx = sx[k] * hx, ly = sy[k] * hy;
    out.push_back({c.x + cs * lx - sn * ly, c.y + sn * lx + cs * ly});
  }
  return out;
}

}  // namespace iaofc::sim
