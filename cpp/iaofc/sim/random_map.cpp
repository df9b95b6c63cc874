#include "iaofc/sim/random_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "iaofc/core/counter_stream.hpp"
#include "iaofc/core/number_text.hpp"
#include "iaofc/core/pi.hpp"

namespace iaofc::sim {
using core::number_text;
using core::kPi;

namespace {

// Draw `draw` of the map for `seed` on the empty (validated) map, from sub-stream `draw` of
// the seed's stream (the purpose word's top byte; draw 0 is the original stream, so the map
// a seed gives without ensure_path, or with it when its first draw has a path, is unchanged).
Map draw_random_map(const Map& empty, std::uint64_t seed, int draw, const RandomMapOptions& o) {
  Map m = empty;
  // Key: the seed; counter (block, 0, purpose | draw << 24, 0).
  core::Philox32Stream rng(core::seed_key(seed),
                           {{0, 0, 0x4d4150u /* "MAP" */ | (static_cast<std::uint32_t>(draw) << 24), 0}}, 0);
  auto clear_of_ends = [&](const Shape& s, double r) {
    return s.distance_to(m.start) >= r && s.distance_to(m.goal) >= r;
  };
  auto draw_shape = [&]() -> Shape {
    const double size = rng.uniform(o.min_size, o.max_size);
    const double R = 0.5 * size;
    const Vec2 c{rng.uniform(R, m.width - R), rng.uniform(R, m.height - R)};
    const double u = rng.uniform();
    if (u < o.concave_fraction) {
      // Star-shaped polygon: sorted angles, radii varying a lot -> concave, always simple.
      const int n = rng.integer(6, 12);
      Polygon p;
      const double phase = rng.uniform(0, 2 * kPi);
      for (int k = 0; k < n; ++k) {
        const double a = phase + 2 * kPi * (k + rng.uniform(0.1, 0.9)) / n;
        const double r = R * (k % 2 == 0 ? rng.uniform(0.75, 1.0) : rng.uniform(0.3, 0.6));
        p.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
      }
      return Shape::polygon(std::move(p));
    }
    const double k = (u - o.concave_fraction) / std::max(1e-12, 1 - o.concave_fraction);
    if (k < 0.35) return Shape::circle(c, R);
    if (k < 0.7) return Shape::rect(c, size, rng.uniform(0.3, 1.0) * size, rng.uniform(0, 180));
    const int n = rng.integer(3, 8);  // convex: points on a circle in angle order
    Polygon p;
    const double phase = rng.uniform(0, 2 * kPi);
    for (int j = 0; j < n; ++j) {
      const double a = phase + 2 * kPi * (j + rng.uniform(0.2, 0.8)) / n;
      p.push_back({c.x + R * std::cos(a), c.y + R * std::sin(a)});
    }
    return Shape::polygon(std::move(p));
  };
  for (int attempt = 0; static_cast<int>(m.obstacles.size()) < o.num_obstacles && attempt < 100 * o.num_obstacles + 100;
       ++attempt) {
    Shape s = draw_shape();
    if (!shape_problem(s, m).empty() || !clear_of_ends(s, o.free_radius)) continue;
    m.obstacles.push_back(std::move(s));
  }
  for (int attempt = 0; static_cast<int>(m.dynamic.size()) < o.num_dynamic && attempt < 1000; ++attempt) {
    DynamicObstacle d;
    const Vec2 c{rng.uniform(30, m.width - 30), rng.uniform(30, m.height - 30)};
    d.shape = Shape::rect(c, 40, 20, 0);
    d.mode = MotionMode::Bounce;
    d.speed = o.dynamic_speed;
    d.waypoints = {{rng.uniform(30, m.width - 30), rng.uniform(30, m.height - 30)}};
    if (!shape_problem(d.shape, m).empty() || !clear_of_ends(d.shape, o.free_radius)) continue;
    m.dynamic.push_back(std::move(d));
  }
  validate_map(m);
  return m;
}

}  // namespace

static_assert(kRandomMapPathAttempts < 256, "the draw index takes the purpose word's top byte");

Map random_map(std::uint64_t seed, const RandomMapOptions& o) {
  if (!(o.min_size > 0) || !(o.max_size >= o.min_size) || !std::isfinite(o.max_size))
    throw std::invalid_argument("min_size, max_size: need 0 < min_size <= max_size");
  if (o.num_obstacles < 0 || o.num_obstacles > 10000) throw std::invalid_argument("num_obstacles: must be in [0, 10000]");
  if (o.num_dynamic < 0 || o.num_dynamic > 100) throw std::invalid_argument("num_dynamic: must be in [0, 100]");
  if (!(o.concave_fraction >= 0 && o.concave_fraction <= 1)) throw std::invalid_argument("concave_fraction: must be in [0, 1]");
  if (!(o.free_radius >= kStartGoalClearance) || !std::isfinite(o.free_radius))
    throw std::invalid_argument("free_radius: must be >= " + number_text(kStartGoalClearance));
  if (!std::isfinite(o.dynamic_speed) || o.dynamic_speed < 0) throw std::invalid_argument("dynamic_speed: must be >= 0");
  if (!std::isfinite(o.path_clearance) || !(o.path_clearance > 0))
    throw std::invalid_argument("path_clearance: must be a finite number > 0, got " + number_text(o.path_clearance));
  if (!std::isfinite(o.path_resolution) || !(o.path_resolution > 0))
    throw std::invalid_argument("path_resolution: must be a finite number > 0, got " + number_text(o.path_resolution));
  Map empty;
  empty.name = "random-" + std::to_string(seed);
  empty.width = o.width;
  empty.height = o.height;
  empty.start = o.start;
  empty.goal = o.goal;
  validate_map(empty);  // size, start and goal
  if (!o.ensure_path) return draw_random_map(empty, seed, 0, o);
  // The free-space grid's own size limit, named after this function's option.
  if (std::ceil(o.width / o.path_resolution) * std::ceil(o.height / o.path_resolution) >
      static_cast<double>(kMaxFreeSpaceCells))
    throw std::invalid_argument("path_resolution: " + number_text(o.path_resolution) + " gives more than " +
                                number_text(static_cast<double>(kMaxFreeSpaceCells)) + " grid cells on a " +
                                number_text(o.width) + " x " + number_text(o.height) +
                                " map; use a coarser path_resolution or turn ensure_path off");
  for (const auto& [p, what] : {std::pair{o.start, "start"}, std::pair{o.goal, "goal"}}) {
    const double edge = std::min(std::min(p.x, o.width - p.x), std::min(p.y, o.height - p.y));
    if (edge < o.path_clearance)
      throw std::invalid_argument(std::string("path_clearance: ") + what + " is " + number_text(edge) +
                                  " from the map edge, less than path_clearance " + number_text(o.path_clearance) +
                                  ", so no map can have a path (lower path_clearance or turn ensure_path off)");
  }
  for (int k = 0; k < kRandomMapPathAttempts; ++k) {
    Map m = draw_random_map(empty, seed, k, o);
    if (path_exists(m, o.path_clearance, o.path_resolution)) return m;
  }
  throw std::invalid_argument(
      "ensure_path: none of " + std::to_string(kRandomMapPathAttempts) + " maps drawn for seed " +
      std::to_string(seed) + " has a path from start to goal with path_clearance " + number_text(o.path_clearance) +
      " (path_resolution " + number_text(o.path_resolution) + ", num_obstacles " + std::to_string(o.num_obstacles) +
      ", max_size " + number_text(o.max_size) + ", num_dynamic " + std::to_string(o.num_dynamic) +
      "); lower num_obstacles, max_size or path_clearance, or turn ensure_path off");
}

}  // namespace iaofc::sim
