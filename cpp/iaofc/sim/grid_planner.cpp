#include "iaofc/sim/grid_planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "iaofc/sim/costmap.hpp"

namespace iaofc::sim {
namespace {
constexpr double kSqrt2 = 1.4142135623730951;

// Octile distance in cells from (i, j) to (gi, gj), times the cheapest cell cost.
double heuristic(int i, int j, int gi, int gj) {
  const int dx = std::abs(i - gi), dy = std::abs(j - gj);
  const int lo = std::min(dx, dy), hi = std::max(dx, dy);
  return 50.0 * ((hi - lo) + kSqrt2 * lo);
}
}  // namespace

void GridPlanner::reset(int nx, int ny) {
  const std::size_t n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  if (nx_ == nx && ny_ == ny && seen_.size() == n) return;
  nx_ = nx;
  ny_ = ny;
  stamp_ = 0;
  seen_.assign(n, 0);
  closed_.assign(n, 0);
  g_.assign(n, 0.0);
  parent_.assign(n, -1);
  heap_.assign(n, Open{0.0, 0.0, 0});
  pos_.assign(n, -1);
  path_.clear();
  path_.reserve(n);
}

void GridPlanner::sift_up(int k) {
  const Open e = heap_[k];
  while (k > 0) {
    const int p = (k - 1) / 2;
    if (!less(e, heap_[p])) break;
    heap_[k] = heap_[p];
    pos_[heap_[k].cell] = k;
    k = p;
  }
  heap_[k] = e;
  pos_[e.cell] = k;
}

void GridPlanner::sift_down(int k) {
  const Open e = heap_[k];
  for (;;) {
    int m = 2 * k + 1;
    if (m >= heap_size_) break;
    if (m + 1 < heap_size_ && less(heap_[m + 1], heap_[m])) ++m;
    if (!less(heap_[m], e)) break;
    heap_[k] = heap_[m];
    pos_[heap_[k].cell] = k;
    k = m;
  }
  heap_[k] = e;
  pos_[e.cell] = k;
}

bool GridPlanner::plan(const std::uint8_t* cost, int start, int goal) {
  path_.clear();
  cost_ = 0.0;
  expanded_ = 0;
  if (++stamp_ == 0) {  // wrapped: forget every earlier plan
    std::fill(seen_.begin(), seen_.end(), 0u);
    stamp_ = 1;
  }
  // A lethal goal cannot be entered (an inscribed one only from an inscribed start region,
  // which the rule below allows).
  if (cost[goal] >= kCostLethal) return false;
  const int gi = goal % nx_, gj = goal / nx_;
  seen_[start] = stamp_;
  closed_[start] = 0;
  g_[start] = 0.0;
  parent_[start] = -1;
  heap_[0] = Open{heuristic(start % nx_, start / nx_, gi, gj), 0.0, start};
  pos_[start] = 0;
  heap_size_ = 1;
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, -1, 1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, 1, -1, -1};
  bool found = false;
  while (heap_size_ > 0) {
    const int u = heap_[0].cell;
    pos_[u] = -1;
    --heap_size_;
    if (heap_size_ > 0) {
      heap_[0] = heap_[heap_size_];
      sift_down(0);
    }
    closed_[u] = 1;
    ++expanded_;
    if (u == goal) {
      found = true;
      break;
    }
    const int ui = u % nx_, uj = u / nx_;
    const bool inside = cost[u] >= kCostInscribed;  // may enter inscribed cells
    auto enterable = [&](int i, int j) {
      if (i < 0 || i >= nx_ || j < 0 || j >= ny_) return false;
      const std::uint8_t c = cost[j * nx_ + i];
      return c < kCostInscribed || (inside && c == kCostInscribed);
    };
    bool side[4];  // the four orthogonal neighbours first: the diagonals need two of them
    for (int k = 0; k < 8; ++k) {
      const int i = ui + kDx[k], j = uj + kDy[k];
      if (k < 4) {
        side[k] = enterable(i, j);
        if (!side[k]) continue;
      } else if (!(side[kDx[k] > 0 ? 0 : 1] && side[kDy[k] > 0 ? 2 : 3] && enterable(i, j))) {
        continue;
      }
      const int v = j * nx_ + i;
      const bool fresh = seen_[v] != stamp_;
      if (!fresh && closed_[v]) continue;
      const int c = cost[v];
      const double g = g_[u] + (k >= 4 ? kSqrt2 : 1.0) * navfn_cell_cost(c);
      if (!fresh && !(g < g_[v])) continue;
      g_[v] = g;
      parent_[v] = u;
      const Open e{g + heuristic(i, j, gi, gj), g, v};
      if (fresh) {
        seen_[v] = stamp_;
        closed_[v] = 0;
        heap_[heap_size_] = e;
        pos_[v] = heap_size_;
        ++heap_size_;
      } else {
        heap_[pos_[v]] = e;
      }
      sift_up(pos_[v]);
    }
  }
  // Leave no cell marked open for the next plan's freshness test.
  for (int k = 0; k < heap_size_; ++k) pos_[heap_[k].cell] = -1;
  heap_size_ = 0;
  if (!found) return false;
  for (int c = goal; c != -1; c = parent_[c]) path_.push_back(c);
  std::reverse(path_.begin(), path_.end());
  cost_ = g_[goal];
  return true;
}

}  // namespace iaofc::sim
