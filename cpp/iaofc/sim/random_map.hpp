// random_map: valid maps drawn from a seed, optionally redrawn until a path exists. Above
// free_space (which it asks for the path), so map.hpp stays plain data and validation.
#pragma once
#include <cstdint>

#include "iaofc/sim/free_space.hpp"
#include "iaofc/sim/map.hpp"

namespace iaofc::sim {

struct RandomMapOptions {
  double width = 500.0, height = 500.0;
  Vec2 start{10.0, 10.0};
  Vec2 goal{450.0, 450.0};
  int num_obstacles = 15;
  double min_size = 20.0, max_size = 70.0;  // obstacle diameter range
  double concave_fraction = 0.3;            // share of concave (L / U shaped) polygons
  int num_dynamic = 0;
  double dynamic_speed = 20.0;
  double free_radius = 25.0;  // no obstacle within this distance of start and goal
  // Redraw until path_exists(map, path_clearance, path_resolution) (free_space.hpp): a path
  // from start to goal around the static obstacles, for a robot of radius 5 with a margin.
  bool ensure_path = true;
  double path_clearance = kDefaultPathClearance;
  double path_resolution = kDefaultPathResolution;
};

// Draws random_map makes at most with ensure_path before it gives up.
constexpr int kRandomMapPathAttempts = 100;

// A valid map drawn from a Philox stream keyed by `seed`: the same seed, the same map.
// Start and goal are always free (nothing within free_radius of either). With ensure_path,
// draw k (k = 0, 1, ...) uses the k-th sub-stream of the seed and the first draw whose static
// obstacles leave a path (path_exists) is returned; draw 0 is the map the seed gives without
// ensure_path. Throws std::invalid_argument naming the options when none of
// kRandomMapPathAttempts draws has a path, or when start or goal is closer than
// path_clearance to the map edge (no draw could have one).
Map random_map(std::uint64_t seed, const RandomMapOptions& options = {});

}  // namespace iaofc::sim
