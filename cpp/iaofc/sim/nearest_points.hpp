// Exact nearest-point distances for many queries against one set of points (DWA's rollouts
// against a scan's hit points): a grid of square cells over a region and, per cell visited,
// the points that can be nearest to a query inside it, so that a query scans a short list
// instead of every point. Squared distances are computed as a scan of every point computes
// them, and a minimum does not depend on the order, so every answer has that scan's bits.
#pragma once
#include <cstddef>
#include <vector>

#include "iaofc/sim/geometry.hpp"

namespace iaofc::sim {

// Not thread-safe: one per thread (DWA keeps one per instance).
class NearestPoints {
 public:
  NearestPoints();
  // Room for reset() with up to `points` points, so that neither reset nor d2 allocates.
  void reserve(std::size_t points);
  // The points, a square region [centre - extent, centre + extent]^2 of cells of side `cell`
  // (larger if the region would be over 64 cells wide), and a cutoff: queries need only be
  // exact when the nearest point is within it.
  void reset(const std::vector<Vec2>& points, Vec2 centre, double extent, double cell, double cutoff);
  // min over the points of (px - x)^2 + (py - y)^2 (inf if there are none), with the bits of
  // a scan of every point, whenever that minimum is at most cutoff^2; otherwise a value of at
  // least cutoff^2 (possibly inf). Queries outside the region scan every point.
  double d2(double x, double y);
  std::size_t size() const { return n_; }

  using Kernel = double (*)(const double*, const double*, std::size_t, double, double);
  // reserve() leaves room for the lists of this many cells of every point.
  static constexpr std::size_t kListRoom = 24;

 private:
  void build(std::size_t cell);
  Kernel kernel_;  // nearest_d2's choice for this CPU
  std::size_t n_ = 0, n8_ = 0;
  std::vector<double> x_, y_;  // the points, padded to a multiple of 8 with +inf
  double x0_ = 0, y0_ = 0, cell_ = 1, inv_cell_ = 1, half_diag_ = 0, cutoff_ = 0;
  int side_ = 0;                    // cells per row (0: no grid)
  std::vector<int> first_, count_;  // per cell: its list in lx_ / ly_, or not built / every point
  std::vector<double> lx_, ly_;     // the cells' lists, each padded to a multiple of 8
};

// min over the n8 points xs, ys (n8 a multiple of 8, +inf padding never wins) of the squared
// distance to (x, y): AVX2 where the CPU has it, two lanes (SSE2 / NEON) otherwise, the same
// bits as a plain loop on both.
double nearest_d2(const double* xs, const double* ys, std::size_t n8, double x, double y);
// The two-lane kernel alone (the tests compare it with the one chosen).
double nearest_d2_baseline(const double* xs, const double* ys, std::size_t n8, double x, double y);

}  // namespace iaofc::sim
