// A sensed occupancy grid with inflation, as move_base's costmap_2d builds it from a laser
// (its obstacle layer and inflation layer): the robot starts knowing only the map's bounds
// (every cell unknown, and unknown is free); each scan clears the cells along its beams and
// marks the cells of its hits; the cost of a cell falls with its distance to the nearest
// marked cell (or to the bounds). docs/sim.md, "Sensed costmap".
//
// - Cells: `resolution` a side over [0, width] x [0, height] of the map; cell (i, j) covers
//   [i h, (i + 1) h) x [j h, (j + 1) h), index j nx + i.
// - Clearing (costmap_2d's raytraceFreespace): for every hit point, the cells of the integer
//   Bresenham line from the sensor's cell to the hit's cell (the hit clipped to
//   raytrace_range from the sensor), both ends included, are cleared; the line stops where it
//   leaves the grid. Beams without a return (misses, dropouts) neither clear nor mark, as
//   laser_geometry drops readings at the maximum range.
// - Marking, after all clearing (so the scan's own hits survive it): the cell of every hit
//   closer than obstacle_range to the sensor is marked (a hit outside the grid is ignored:
//   the bounds are known already).
// - Cost of a cell at distance d (cell centre to cell centre, metres) from the nearest marked
//   cell, and from the bounds as if the cells just outside the grid were marked (costmap_2d's
//   InflationLayer::computeCost): 254 (lethal) at d = 0; 253 (inscribed) for d <= inscribed
//   radius; 252 exp(-cost_scaling_factor (d - inscribed)) truncated, for d up to the
//   inflation radius rounded up to whole cells; 0 beyond. The cost is the largest over all
//   marked cells. Cells within the inscribed radius are inflated even when it exceeds the
//   inflation radius (costmap_2d would not inflate them: a disc must never plan there).
// - Kept exact incrementally: each cell counts the marked cells around it per distinct cost
//   of the neighbourhood (a few levels: lethal, inscribed, the decay band's values), so a
//   newly marked or cleared cell updates its neighbourhood's counts and costs in O(stencil).
// Deterministic (no dependence on the order of the hits). reset() allocates; update() does
// not.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "iaofc/sim/geometry.hpp"

namespace iaofc::sim {

// costmap_2d's cost values.
constexpr std::uint8_t kCostFree = 0;
constexpr std::uint8_t kCostInscribed = 253;
constexpr std::uint8_t kCostLethal = 254;
// The grid may have at most this many cells (about 40 bytes each with the planner).
constexpr std::size_t kMaxCostmapCells = 4'000'000;

struct CostmapOptions {
  double resolution = 0.05;          // cell side (map units)
  double obstacle_range = 2.5;       // hits closer than this to the sensor mark
  double raytrace_range = 3.0;       // beams clear up to this far from the sensor
  double inscribed_radius = 0.267;   // cost 253 (impassable for the planner) within this
  double inflation_radius = 0.30;    // decaying cost out to this
  double cost_scaling_factor = 10.0; // costmap_2d's default (the challenge's files give none)
};

class Costmap {
 public:
  Costmap() = default;
  // A grid over [0, width] x [0, height], every cell unknown (free). Allocates (reuses the
  // buffers when they are large enough). Throws std::invalid_argument naming a bad option
  // (resolution, obstacle_range, raytrace_range, inscribed_radius, inflation_radius,
  // cost_scaling_factor) or a grid of more than kMaxCostmapCells cells.
  void reset(double width, double height, const CostmapOptions& o);
  // Clears and marks from one scan: the sensor at `origin`, n hit points.
  void update(Vec2 origin, const Vec2* hits, std::size_t n);
  // Forgets every mark outside the square of side `side` centred at c (move_base's
  // ClearCostmapRecovery: the cells outside become unknown, i.e. free). Does not allocate.
  void clear_outside(Vec2 c, double side);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double resolution() const { return res_; }
  const CostmapOptions& options() const { return o_; }
  // The cell containing p, or -1 outside the grid.
  int cell_of(Vec2 p) const;
  // The cell containing p clamped into the grid.
  int clamped_cell_of(Vec2 p) const;
  Vec2 center(int cell) const { return {(cell % nx_ + 0.5) * res_, (cell / nx_ + 0.5) * res_}; }
  const std::uint8_t* costs() const { return cost_.data(); }  // nx * ny, row-major (j nx + i)
  const std::uint8_t* marked() const { return occ_.data(); }  // 1 = marked (lethal), 0 = free/unknown
  std::size_t num_marked() const { return num_marked_; }
  // The cost of a cell at d cells from a marked one (the formula above; d >= 0).
  std::uint8_t cost_at(double d_cells) const;
  // Cells whose marking changed in the last update (newly marked and newly cleared).
  std::size_t last_added() const { return n_added_; }
  std::size_t last_removed() const { return n_removed_; }

 private:
  void add_mark(int cell);     // counts and costs of the neighbourhood of a new mark
  void remove_mark(int cell);  // ... of a cleared one
  void touch(int cell);
  void clear_cell(int cell);
  CostmapOptions o_;
  double res_ = 0.05;
  int nx_ = 0, ny_ = 0, reach_ = 0;  // reach_: stencil radius in cells
  std::vector<std::uint8_t> occ_, cost_, base_, touched_;
  std::vector<int> touched_list_;
  // The stencil: offsets within reach_ cells, their cost levels (index into level_cost_,
  // costs in decreasing order); cnt_[cell * levels + l]: marks around the cell at level l.
  std::vector<int> sdx_, sdy_, slevel_;
  std::vector<std::uint8_t> level_cost_;
  std::vector<std::uint16_t> cnt_;
  int levels_ = 0;
  std::size_t num_marked_ = 0, n_added_ = 0, n_removed_ = 0;
};

}  // namespace iaofc::sim
