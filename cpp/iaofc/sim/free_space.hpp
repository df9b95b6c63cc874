// Free-space connectivity of a map: is there a path from start to goal that keeps `clearance`
// from every static obstacle and from the map edges? An occupancy grid over the map (cells of
// at most `resolution` map units a side; a cell is blocked when its centre is closer than
// `clearance` to a static obstacle or an edge), searched breadth-first from the start to the
// goal. Moving obstacles are ignored: the answer is about the static map only.
//
// Precisely, with h the cell size (<= resolution) and the start and goal each linked to the
// free cells among the 2 x 2 cell centres around it:
// - the start and goal must themselves be at least `clearance` from every obstacle and edge;
// - if a path is reported, every point of its polyline (start, cell centres, goal) is at least
//   clearance - h / sqrt(2) from every static obstacle and edge (each point of a step is within
//   h / sqrt(2) of one of its free ends; diagonal steps never cut a blocked corner);
// - if a disc of radius clearance + h / sqrt(2) can move from start to goal, a path is reported.
// So the answer is exact up to the grid's resolution.
#pragma once
#include <cstddef>

#include "iaofc/sim/geometry.hpp"
#include "iaofc/sim/map.hpp"
#include "iaofc/sim/robot.hpp"

namespace iaofc::sim {

// Robot radius (RobotConfig's default, 5) plus a margin of 2: with the default resolution a
// reported polyline keeps at least 7 - sqrt(2) ~ 5.6 from every obstacle, so the default robot
// can follow it.
constexpr double kDefaultPathClearance = kPaperRadius + 2.0;
constexpr double kDefaultPathResolution = 2.0;
// The grid may have at most this many cells (about 5 bytes each while searching).
constexpr std::size_t kMaxFreeSpaceCells = 20'000'000;

struct FreeSpacePath {
  bool exists = false;
  // The map's start, the centres of the cells visited (8-connected, fewest steps), the goal;
  // empty when there is no path.
  Polygon points;
};

// The check above, and the path it found. Throws std::invalid_argument for an invalid map
// (validate_map's message), a clearance or resolution that is not a finite number > 0
// ("clearance: ...", "resolution: ..."), or a grid of more than kMaxFreeSpaceCells cells.
FreeSpacePath free_space_path(const Map& map, double clearance = kDefaultPathClearance,
                              double resolution = kDefaultPathResolution);

// free_space_path(...).exists, without building the polyline.
bool path_exists(const Map& map, double clearance = kDefaultPathClearance,
                 double resolution = kDefaultPathResolution);

// The shortest 8-connected path on the same grid (Dijkstra, steps of h and h sqrt(2), no
// corner cutting), from the free cells around the start to those around the goal; unlike
// free_space_path, start and goal need not themselves be `clearance` clear (a map's
// start_goal_clearance may be smaller than a planning clearance). Then shortcut-smoothed:
// from each kept point, the path walks on while the segment to the next grid point keeps
// `clearance` from every static obstacle and edge (segment_clear, exact), and the last such
// point is kept next (the next grid point if none is).
//
// With inflation > 0 the search prefers clearance, as move_base's inflated costmap does: a
// step into a cell whose centre is d from the nearest static obstacle or edge costs its length
// times 1 + weight * ((clearance + inflation - d) / inflation)^2 while d < clearance +
// inflation (so up to 1 + weight beside the blocked cells, 1 beyond the inflation band), and a
// shortcut must keep the least clearance the grid path it replaces had (capped at clearance +
// inflation), so smoothing never pulls the path back against the obstacles it went around.
// inflation = 0 is the plain shortest path above. Same errors as free_space_path (and
// "inflation: ..." / "inflation_weight: ..." for a negative or non-finite value);
// exists = false without a path.
FreeSpacePath shortest_free_path(const Map& map, double clearance, double resolution, double inflation = 0.0,
                                 double inflation_weight = 0.0);

// Does segment ab keep at least `clearance` from every static obstacle (exact distance:
// circles, polygon and rectangle outlines, insides) and from the map edges?
bool segment_clear(const Map& map, Vec2 a, Vec2 b, double clearance);

}  // namespace iaofc::sim
