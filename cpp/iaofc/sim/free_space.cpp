#include "iaofc/sim/free_space.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <utility>
#include <stdexcept>
#include <string>
#include <vector>

#include "iaofc/core/number_text.hpp"

namespace iaofc::sim {
using core::number_text;
namespace {

void check_positive(double v, const char* name) {
  if (!std::isfinite(v) || !(v > 0))
    throw std::invalid_argument(std::string(name) + ": must be a finite number > 0, got " + number_text(v));
}

void check_non_negative(double v, const char* name) {
  if (!std::isfinite(v) || !(v >= 0))
    throw std::invalid_argument(std::string(name) + ": must be a finite number >= 0, got " + number_text(v));
}

// Distance from p to the nearest map edge (the map is [0, w] x [0, h]).
double edge_distance(Vec2 p, const Map& m) {
  return std::min(std::min(p.x, m.width - p.x), std::min(p.y, m.height - p.y));
}

// The occupancy grid: nx x ny cells of hx x hy (<= resolution), row-major, 1 = blocked.
class OccupancyGrid {
 public:
  // band > 0 also records, per free cell, its centre's distance to the nearest static
  // obstacle or edge where that is below clearance + band (distance(); beyond it: +inf).
  OccupancyGrid(const Map& m, double clearance, double resolution, double band = 0.0)
      : map_(m), clearance_(clearance) {
    const double cx = std::ceil(m.width / resolution), cy = std::ceil(m.height / resolution);
    if (cx * cy > static_cast<double>(kMaxFreeSpaceCells))
      throw std::invalid_argument("resolution: " + number_text(resolution) + " gives a grid of " + number_text(cx) + " x " +
                                  number_text(cy) + " cells, more than " + number_text(static_cast<double>(kMaxFreeSpaceCells)) +
                                  "; use a coarser resolution");
    nx_ = std::max(1, static_cast<int>(cx));
    ny_ = std::max(1, static_cast<int>(cy));
    hx_ = m.width / nx_;
    hy_ = m.height / ny_;
    blocked_.assign(static_cast<std::size_t>(nx_) * ny_, 0);
    if (band > 0) distance_.assign(blocked_.size(), HUGE_VAL);
    const double reach = clearance + band;
    // The edges: a centre closer than clearance to one.
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        const double d = edge_distance(centre(i, j), m);
        if (d < clearance) blocked_[index(i, j)] = 1;
        if (band > 0 && d < reach) distance_[index(i, j)] = d;
      }
    // Each static obstacle, only over the cells of its bounding box grown by clearance.
    for (const Shape& s : m.obstacles) {
      const bool circle = s.kind == ShapeKind::Circle;
      const Polygon outline = circle ? Polygon{} : s.outline();
      double x0, x1, y0, y1;
      if (circle) {
        x0 = s.center.x - s.radius; x1 = s.center.x + s.radius;
        y0 = s.center.y - s.radius; y1 = s.center.y + s.radius;
      } else {
        x0 = x1 = outline[0].x;
        y0 = y1 = outline[0].y;
        for (const Vec2& p : outline) {
          x0 = std::min(x0, p.x); x1 = std::max(x1, p.x);
          y0 = std::min(y0, p.y); y1 = std::max(y1, p.y);
        }
      }
      const int i0 = std::max(0, static_cast<int>(std::floor((x0 - reach) / hx_ - 0.5)));
      const int i1 = std::min(nx_ - 1, static_cast<int>(std::ceil((x1 + reach) / hx_ - 0.5)));
      const int j0 = std::max(0, static_cast<int>(std::floor((y0 - reach) / hy_ - 0.5)));
      const int j1 = std::min(ny_ - 1, static_cast<int>(std::ceil((y1 + reach) / hy_ - 0.5)));
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          unsigned char& b = blocked_[index(i, j)];
          if (b && band <= 0) continue;
          const Vec2 c = centre(i, j);
          const double d = circle ? s.distance_to(c) : point_polygon_distance(c, outline);
          if (d < clearance) b = 1;
          if (band > 0 && d < distance_[index(i, j)]) distance_[index(i, j)] = d;
        }
    }
  }

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * nx_ + i; }
  Vec2 centre(int i, int j) const { return {(i + 0.5) * hx_, (j + 0.5) * hy_}; }
  bool blocked(int i, int j) const { return blocked_[index(i, j)] != 0; }
  // The recorded distance of cell k's centre (needs band > 0): +inf beyond clearance + band.
  double distance(std::size_t k) const { return distance_[k]; }

  // At least `clearance` from every static obstacle and edge.
  bool point_free(Vec2 p) const {
    if (edge_distance(p, map_) < clearance_) return false;
    for (const Shape& s : map_.obstacles)
      if (s.distance_to(p) < clearance_) return false;
    return true;
  }

  // The free cells among the 2 x 2 cell centres around p (fewer at the map's edges).
  std::vector<std::size_t> free_cells_around(Vec2 p) const {
    std::vector<std::size_t> out;
    const int i0 = std::clamp(static_cast<int>(std::floor(p.x / hx_ - 0.5)), 0, nx_ - 1);
    const int j0 = std::clamp(static_cast<int>(std::floor(p.y / hy_ - 0.5)), 0, ny_ - 1);
    for (int j = j0; j <= std::min(j0 + 1, ny_ - 1); ++j)
      for (int i = i0; i <= std::min(i0 + 1, nx_ - 1); ++i)
        if (!blocked(i, j)) out.push_back(index(i, j));
    return out;
  }

  // Calls f(n, di, dj) for every cell n one 8-connected step from cell k that a robot can
  // move to: free, inside the grid, and a diagonal step only with both cells it passes between
  // free (no corner cutting). The order is fixed (rows dj = -1..1, then di), so searches built
  // on it are deterministic.
  template <class F>
  void for_each_step(std::size_t k, F&& f) const {
    const int i = static_cast<int>(k % nx_), j = static_cast<int>(k / nx_);
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        if (di == 0 && dj == 0) continue;
        const int a = i + di, b = j + dj;
        if (a < 0 || b < 0 || a >= nx_ || b >= ny_ || blocked(a, b)) continue;
        if (di != 0 && dj != 0 && (blocked(i + di, j) || blocked(i, j + dj))) continue;
        f(index(a, b), di, dj);
      }
  }

 private:
  const Map& map_;
  double clearance_;
  int nx_ = 1, ny_ = 1;
  double hx_ = 1.0, hy_ = 1.0;
  std::vector<unsigned char> blocked_;
  std::vector<double> distance_;
};

FreeSpacePath search(const Map& m, double clearance, double resolution, bool want_path) {
  validate_map(m);
  check_positive(clearance, "clearance");
  check_positive(resolution, "resolution");
  FreeSpacePath out;
  const OccupancyGrid g(m, clearance, resolution);
  if (!g.point_free(m.start) || !g.point_free(m.goal)) return out;
  const std::vector<std::size_t> sources = g.free_cells_around(m.start);
  const std::vector<std::size_t> targets = g.free_cells_around(m.goal);
  if (sources.empty() || targets.empty()) return out;

  // Breadth-first from every source cell; parent -1 = unvisited, -2 = a source.
  const int nx = g.nx(), ny = g.ny();
  std::vector<std::int32_t> parent(static_cast<std::size_t>(nx) * ny, -1);
  std::vector<unsigned char> target(parent.size(), 0);
  for (std::size_t t : targets) target[t] = 1;
  std::vector<std::int32_t> queue;
  queue.reserve(parent.size());
  for (std::size_t s : sources) {
    parent[s] = -2;
    queue.push_back(static_cast<std::int32_t>(s));
  }
  std::int32_t reached = -1;
  for (std::size_t head = 0; head < queue.size() && reached < 0; ++head) {
    const std::int32_t k = queue[head];
    if (target[k]) {
      reached = k;
      break;
    }
    g.for_each_step(static_cast<std::size_t>(k), [&](std::size_t n, int, int) {
      if (parent[n] != -1) return;
      parent[n] = k;
      queue.push_back(static_cast<std::int32_t>(n));
    });
  }
  if (reached < 0) return out;
  out.exists = true;
  if (!want_path) return out;
  Polygon cells;
  for (std::int32_t k = reached; k >= 0; k = parent[k]) cells.push_back(g.centre(k % nx, k / nx));
  out.points.reserve(cells.size() + 2);
  out.points.push_back(m.start);
  out.points.insert(out.points.end(), cells.rbegin(), cells.rend());
  out.points.push_back(m.goal);
  return out;
}

double segment_segment_distance(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (segments_intersect(a, b, c, d)) return 0.0;
  return std::min(std::min(point_segment_distance(a, c, d), point_segment_distance(b, c, d)),
                  std::min(point_segment_distance(c, a, b), point_segment_distance(d, a, b)));
}

}  // namespace

bool segment_clear(const Map& m, Vec2 a, Vec2 b, double clearance) {
  // The free part of the map box is convex: both ends inside it suffice.
  if (edge_distance(a, m) < clearance || edge_distance(b, m) < clearance) return false;
  for (const Shape& s : m.obstacles) {
    if (s.kind == ShapeKind::Circle) {
      if (point_segment_distance(s.center, a, b) < s.radius + clearance) return false;
      continue;
    }
    const Polygon poly = s.outline();
    if (point_in_polygon(a, poly)) return false;
    for (std::size_t k = 0; k < poly.size(); ++k)
      if (segment_segment_distance(a, b, poly[k], poly[(k + 1) % poly.size()]) < clearance) return false;
  }
  return true;
}

FreeSpacePath shortest_free_path(const Map& m, double clearance, double resolution, double inflation,
                                 double inflation_weight) {
  validate_map(m);
  check_positive(clearance, "clearance");
  check_positive(resolution, "resolution");
  check_non_negative(inflation, "inflation");
  check_non_negative(inflation_weight, "inflation_weight");
  const bool inflated = inflation > 0 && inflation_weight > 0;
  FreeSpacePath out;
  const OccupancyGrid g(m, clearance, resolution, inflated ? inflation : 0.0);
  const double reach = clearance + inflation;
  // The step cost's factor for entering cell k (1 without inflation).
  auto factor = [&](std::size_t k) {
    if (!inflated) return 1.0;
    const double d = g.distance(k);
    if (!(d < reach)) return 1.0;
    const double f = (reach - d) / inflation;
    return 1.0 + inflation_weight * f * f;
  };
  const std::vector<std::size_t> sources = g.free_cells_around(m.start);
  const std::vector<std::size_t> targets = g.free_cells_around(m.goal);
  if (sources.empty() || targets.empty()) return out;
  const int nx = g.nx(), ny = g.ny();
  const double hx = m.width / nx, hy = m.height / ny, hd = std::hypot(hx, hy);
  const std::size_t n = static_cast<std::size_t>(nx) * ny;
  std::vector<double> dist(n, HUGE_VAL);
  std::vector<std::int32_t> parent(n, -1);
  std::vector<unsigned char> target(n, 0), done(n, 0);
  for (std::size_t t : targets) target[t] = 1;
  using Item = std::pair<double, std::int32_t>;
  std::vector<Item> heap;
  auto push = [&](double d, std::int32_t k) {
    heap.push_back({d, k});
    std::push_heap(heap.begin(), heap.end(), std::greater<Item>());
  };
  for (std::size_t s : sources) {
    // Joined to the start by a straight step, like free_space_path.
    dist[s] = norm(g.centre(static_cast<int>(s % nx), static_cast<int>(s / nx)) - m.start);
    parent[s] = -2;
    push(dist[s], static_cast<std::int32_t>(s));
  }
  std::int32_t reached = -1;
  double reached_cost = HUGE_VAL;
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), std::greater<Item>());
    const auto [d, k] = heap.back();
    heap.pop_back();
    if (done[k] || d > dist[k]) continue;
    if (d >= reached_cost) break;
    done[k] = 1;
    if (target[k]) {
      const double total = d + norm(m.goal - g.centre(k % nx, k / nx));
      if (total < reached_cost) {
        reached_cost = total;
        reached = k;
      }
    }
    g.for_each_step(static_cast<std::size_t>(k), [&, d = d, k = k](std::size_t nb, int di, int dj) {
      const double nd = d + (di != 0 && dj != 0 ? hd : (di != 0 ? hx : hy)) * factor(nb);
      if (nd < dist[nb]) {
        dist[nb] = nd;
        parent[nb] = k;
        push(nd, static_cast<std::int32_t>(nb));
      }
    });
  }
  if (reached < 0) return out;
  Polygon raw;
  for (std::int32_t k = reached; k >= 0; k = parent[k]) raw.push_back(g.centre(k % nx, k / nx));
  raw.push_back(m.start);
  std::reverse(raw.begin(), raw.end());
  raw.push_back(m.goal);
  // Shortcuts: from each kept point, walk on while the next point is still visible
  // (segment_clear), and keep the last visible one (linear in the path, not quadratic).
  // Inflated, "visible" also means no closer to the obstacles than the grid path in between.
  std::vector<double> point_clearance;
  if (inflated) {
    point_clearance.reserve(raw.size());
    for (const Vec2& p : raw) {
      double d = std::min(reach, edge_distance(p, m));
      for (const Shape& sh : m.obstacles) d = std::min(d, sh.distance_to(p));
      point_clearance.push_back(std::max(clearance, d));
    }
  }
  out.exists = true;
  out.points.push_back(raw.front());
  std::size_t i = 0;
  while (i + 1 < raw.size()) {
    std::size_t next = i + 1;
    double need = inflated ? std::min(point_clearance[i], point_clearance[next]) : clearance;
    while (next + 1 < raw.size()) {
      const double need_next = inflated ? std::min(need, point_clearance[next + 1]) : clearance;
      if (!segment_clear(m, raw[i], raw[next + 1], need_next)) break;
      need = need_next;
      ++next;
    }
    out.points.push_back(raw[next]);
    i = next;
  }
  return out;
}

FreeSpacePath free_space_path(const Map& map, double clearance, double resolution) {
  return search(map, clearance, resolution, true);
}

bool path_exists(const Map& map, double clearance, double resolution) {
  return search(map, clearance, resolution, false).exists;
}

}  // namespace iaofc::sim
