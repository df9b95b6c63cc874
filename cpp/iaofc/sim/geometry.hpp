// Plane geometry for map validation and Box2D preparation: simple-polygon checks,
// convex decomposition (ear clipping + Hertel-Mehlhorn merging), distances.
// Map units, doubles; Box2D never sees a shape these functions have not accepted.
#pragma once
#include <cmath>
#include <string>
#include <vector>

namespace iaofc::sim {

struct Vec2 {
  double x = 0.0, y = 0.0;
};
inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline bool operator==(Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double norm(Vec2 a) { return std::hypot(a.x, a.y); }

using Polygon = std::vector<Vec2>;

// Shortest edge Box2D accepts without welding vertices (0.5 * linear slop at scale 0.1,
// with a safety factor), and the smallest convex piece area, in map units.
constexpr double kMinEdgeLength = 0.05;
constexpr double kMinPieceArea = 1e-3;
constexpr int kMaxPieceVertices = 8;  // b2_maxPolygonVertices
// Most points a polygon may have: the simplicity check and the decomposition are
// super-linear, so a bound keeps a malformed map from hanging the loader.
constexpr std::size_t kMaxPolygonPoints = 1000;

// Shoelace area, positive for counter-clockwise winding.
double signed_area(const Polygon& p);
Vec2 centroid(const Polygon& p);
// True if every turn is counter-clockwise or straight (tolerance relative to edge lengths).
bool is_convex_ccw(const Polygon& p);
// Closed segments ab and cd share at least one point.
bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d);
double point_segment_distance(Vec2 p, Vec2 a, Vec2 b);
// Even-odd rule; points on the boundary may go either way.
bool point_in_polygon(Vec2 p, const Polygon& poly);
// Distance from p to the polygon's boundary, 0 if p is inside.
double point_polygon_distance(Vec2 p, const Polygon& poly);

// Empty if `p` is a simple polygon Box2D can take (after decomposition), otherwise what is
// wrong with it, e.g. "self-intersecting (edges 2 and 5)". Checks: 3..kMaxPolygonPoints points, finite
// coordinates, no two consecutive points closer than kMinEdgeLength, no edge folding back
// on its neighbour, no two non-adjacent edges touching, non-zero area.
std::string polygon_problem(const Polygon& p);

// Counter-clockwise copy with straight (collinear) vertices removed.
Polygon normalized_polygon(const Polygon& p);

// Convex pieces (counter-clockwise, each with 3..max_vertices vertices) whose union is the
// simple polygon `p` (any winding); their areas sum to |signed_area(p)|. Throws
// std::invalid_argument if polygon_problem(p) is not empty or a piece would be degenerate
// (area < kMinPieceArea, two vertices closer than kMinEdgeLength, or thinner than that).
std::vector<Polygon> convex_decomposition(const Polygon& p, int max_vertices = kMaxPieceVertices);

// The four corners of a w x h rectangle centred at c, rotated by angle_rad, counter-clockwise.
Polygon rect_corners(Vec2 c, double w, double h, double angle_rad);

}  // namespace iaofc::sim
