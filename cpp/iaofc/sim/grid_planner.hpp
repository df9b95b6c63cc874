// The global planner on a Costmap, navfn-like: the cheapest 8-connected path over the grid's
// cells with navfn's cell costs (setCostmap: a cell of cost c < 253 costs 50 + floor(0.8 c),
// COST_NEUTRAL + COST_FACTOR c; cells of cost >= 253, inscribed or lethal, are obstacles).
// A step into a cell costs its length in cells (1, or sqrt 2 diagonally) times that cell's
// cost; a diagonal step needs both cells beside it enterable (no corner cutting).
//
// The search is A* with the octile distance times 50 as heuristic (admissible and
// consistent: no step costs less than 50 a cell), so the path's cost is Dijkstra's (navfn's
// default search), found with fewer expansions. navfn differs in two ways: its potential is
// interpolated over the 4 neighbours (an eikonal solution, so its paths are not bound to 45
// degree steps) and its path follows the potential's gradient; here the path is the grid path.
//
// A robot whose own cell is inscribed or lethal (its centre within the inscribed radius of a
// mark, e.g. a cell's rounding next to an obstacle) may leave through inscribed cells: from a
// cell of cost >= 253 the search may enter inscribed cells (never lethal ones); from a cell
// below 253 it may not. So a plan exists out of such a spot whenever the inscribed region
// around the robot borders free space.
//
// reset() allocates; plan() does not (it reuses per-cell arrays keyed by a plan counter).
#pragma once
#include <cstdint>
#include <vector>

namespace iaofc::sim {

// navfn's cell cost of a costmap cost c < 253.
constexpr int navfn_cell_cost(int c) { return 50 + (8 * c) / 10; }

class GridPlanner {
 public:
  GridPlanner() = default;
  void reset(int nx, int ny);
  // The cheapest path from cell `start` to cell `goal` on costs (nx * ny, row-major). Returns
  // whether one exists; then cells() holds it from start to goal and cost() its cost.
  bool plan(const std::uint8_t* costs, int start, int goal);
  const std::vector<int>& cells() const { return path_; }
  double cost() const { return cost_; }
  int expanded() const { return expanded_; }  // cells expanded by the last plan

 private:
  // An open cell with its keys (kept in the heap entry: no indirection when comparing).
  struct Open {
    double f, g;
    int cell;
  };
  // Lower f first; on ties the deeper cell (larger g), then the lower index: a total order,
  // so the search is deterministic.
  static bool less(const Open& a, const Open& b) {
    if (a.f != b.f) return a.f < b.f;
    if (a.g != b.g) return a.g > b.g;
    return a.cell < b.cell;
  }
  void sift_up(int k);
  void sift_down(int k);
  int nx_ = 0, ny_ = 0;
  std::uint32_t stamp_ = 0;
  std::vector<std::uint32_t> seen_;  // == stamp_: g_ and parent_ valid this plan
  std::vector<std::uint8_t> closed_;
  std::vector<double> g_;
  std::vector<int> parent_, pos_;
  std::vector<Open> heap_;
  int heap_size_ = 0;
  std::vector<int> path_;
  double cost_ = 0.0;
  int expanded_ = 0;
};

}  // namespace iaofc::sim
