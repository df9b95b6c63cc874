#include "iaofc/sim/costmap.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <string>

#include "iaofc/core/number_text.hpp"

namespace iaofc::sim {
namespace {
void require(bool ok, const char* name, double v, const char* what) {
  if (!ok) throw std::invalid_argument(std::string(name) + ": must be " + what + ", got " + core::number_text(v));
}
}  // namespace

std::uint8_t Costmap::cost_at(double d) const {
  if (d == 0.0) return kCostLethal;
  const double dm = d * res_;
  if (dm <= o_.inscribed_radius) return kCostInscribed;
  if (d > reach_) return kCostFree;
  const double f = std::exp(-o_.cost_scaling_factor * (dm - o_.inscribed_radius));
  return static_cast<std::uint8_t>((kCostInscribed - 1) * f);
}

void Costmap::reset(double width, double height, const CostmapOptions& o) {
  require(std::isfinite(o.resolution) && o.resolution > 0, "path_resolution", o.resolution, "> 0");
  require(std::isfinite(o.obstacle_range) && o.obstacle_range > 0, "obstacle_range", o.obstacle_range, "> 0");
  require(std::isfinite(o.raytrace_range) && o.raytrace_range > 0, "raytrace_range", o.raytrace_range, "> 0");
  require(std::isfinite(o.inscribed_radius) && o.inscribed_radius >= 0, "inscribed_radius", o.inscribed_radius,
          ">= 0");
  require(std::isfinite(o.inflation_radius) && o.inflation_radius >= 0, "inflation_radius", o.inflation_radius,
          ">= 0");
  require(std::isfinite(o.cost_scaling_factor) && o.cost_scaling_factor >= 0, "cost_scaling_factor",
          o.cost_scaling_factor, ">= 0");
  const double cx = std::ceil(width / o.resolution - 1e-9), cy = std::ceil(height / o.resolution - 1e-9);
  if (!(cx >= 1 && cy >= 1 && cx * cy <= static_cast<double>(kMaxCostmapCells)))
    throw std::invalid_argument("path_resolution: the costmap would have " + core::number_text(cx * cy) +
                                " cells (at most " + core::number_text(static_cast<double>(kMaxCostmapCells)) +
                                "): use a coarser path_resolution");
  o_ = o;
  res_ = o.resolution;
  nx_ = static_cast<int>(cx);
  ny_ = static_cast<int>(cy);
  // Stencil radius in cells: costmap_2d's cellDistance (rounded up), at least the inscribed.
  reach_ = static_cast<int>(std::ceil(std::max(o.inflation_radius, o.inscribed_radius) / res_ - 1e-9));
  const std::size_t n = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  occ_.assign(n, 0);
  touched_.assign(n, 0);
  touched_list_.clear();
  touched_list_.reserve(n);
  sdx_.clear();
  sdy_.clear();
  slevel_.clear();
  level_cost_.clear();
  std::vector<std::uint8_t> scost;
  for (int dy = -reach_; dy <= reach_; ++dy)
    for (int dx = -reach_; dx <= reach_; ++dx) {
      const double d = std::sqrt(static_cast<double>(dx * dx + dy * dy));
      if (d > reach_) continue;
      const std::uint8_t c = cost_at(d);
      if (c == kCostFree) continue;
      sdx_.push_back(dx);
      sdy_.push_back(dy);
      scost.push_back(c);
      if (std::find(level_cost_.begin(), level_cost_.end(), c) == level_cost_.end()) level_cost_.push_back(c);
    }
  std::sort(level_cost_.begin(), level_cost_.end(), std::greater<>());
  for (const std::uint8_t c : scost)
    slevel_.push_back(static_cast<int>(std::find(level_cost_.begin(), level_cost_.end(), c) - level_cost_.begin()));
  levels_ = static_cast<int>(level_cost_.size());
  if (static_cast<double>(levels_) * static_cast<double>(n) > 64e6)
    throw std::invalid_argument("inflation_radius: " + core::number_text(o.inflation_radius) + " gives " +
                                std::to_string(levels_) + " cost levels over " + std::to_string(n) +
                                " cells, more than 64e6 counters: use a smaller inflation_radius or a coarser "
                                "path_resolution");
  cnt_.assign(static_cast<std::size_t>(levels_) * n, 0);
  // The bounds: as if the cells just outside the grid were marked (the nearest one is
  // straight across the nearest edge).
  base_.assign(n, 0);
  for (int j = 0; j < ny_; ++j)
    for (int i = 0; i < nx_; ++i) {
      const int d = std::min({i + 1, nx_ - i, j + 1, ny_ - j});
      base_[static_cast<std::size_t>(j) * nx_ + i] = d <= reach_ ? cost_at(d) : kCostFree;
    }
  cost_ = base_;
  num_marked_ = n_added_ = n_removed_ = 0;
}

void Costmap::clear_outside(Vec2 c, double side) {
  const double x0 = c.x - 0.5 * side, y0 = c.y - 0.5 * side, x1 = x0 + side, y1 = y0 + side;
  for (int j = 0; j < ny_; ++j)
    for (int i = 0; i < nx_; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * nx_ + i;
      if (!occ_[k]) continue;
      const double x = (i + 0.5) * res_, y = (j + 0.5) * res_;
      if (x >= x0 && x <= x1 && y >= y0 && y <= y1) continue;
      occ_[k] = 0;
      --num_marked_;
      remove_mark(static_cast<int>(k));
    }
}

int Costmap::cell_of(Vec2 p) const {
  const double fx = std::floor(p.x / res_), fy = std::floor(p.y / res_);
  if (!(fx >= 0 && fx < nx_ && fy >= 0 && fy < ny_)) return -1;
  return static_cast<int>(fy) * nx_ + static_cast<int>(fx);
}

int Costmap::clamped_cell_of(Vec2 p) const {
  const double fx = std::floor(p.x / res_), fy = std::floor(p.y / res_);
  const int i = fx >= nx_ ? nx_ - 1 : fx >= 0 ? static_cast<int>(fx) : 0;
  const int j = fy >= ny_ ? ny_ - 1 : fy >= 0 ? static_cast<int>(fy) : 0;
  return j * nx_ + i;
}

void Costmap::touch(int c) {
  if (touched_[static_cast<std::size_t>(c)]) return;
  touched_[static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(1 + occ_[static_cast<std::size_t>(c)]);
  touched_list_.push_back(c);
}

void Costmap::clear_cell(int c) {
  touch(c);
  occ_[static_cast<std::size_t>(c)] = 0;
  --num_marked_;
}

void Costmap::add_mark(int c) {
  const int ci = c % nx_, cj = c / nx_;
  const std::size_t m = sdx_.size();
  const bool inner = ci >= reach_ && ci < nx_ - reach_ && cj >= reach_ && cj < ny_ - reach_;
  for (std::size_t k = 0; k < m; ++k) {
    const int i = ci + sdx_[k], j = cj + sdy_[k];
    if (!inner && (i < 0 || i >= nx_ || j < 0 || j >= ny_)) continue;
    const std::size_t t = static_cast<std::size_t>(j) * nx_ + i;
    const int l = slevel_[k];
    ++cnt_[t * levels_ + l];
    cost_[t] = std::max(cost_[t], level_cost_[l]);
  }
}

void Costmap::remove_mark(int c) {
  const int ci = c % nx_, cj = c / nx_;
  const std::size_t m = sdx_.size();
  const bool inner = ci >= reach_ && ci < nx_ - reach_ && cj >= reach_ && cj < ny_ - reach_;
  for (std::size_t k = 0; k < m; ++k) {
    const int i = ci + sdx_[k], j = cj + sdy_[k];
    if (!inner && (i < 0 || i >= nx_ || j < 0 || j >= ny_)) continue;
    const std::size_t t = static_cast<std::size_t>(j) * nx_ + i;
    const int l = slevel_[k];
    std::uint16_t* cnt = &cnt_[t * levels_];
    if (--cnt[l] != 0 || cost_[t] != level_cost_[l] || base_[t] >= cost_[t]) continue;
    // The last mark at this cell's cost is gone: its cost is the next level still counted.
    int h = l + 1;
    while (h < levels_ && cnt[h] == 0) ++h;
    cost_[t] = std::max(base_[t], h < levels_ ? level_cost_[h] : kCostFree);
  }
}

void Costmap::update(Vec2 origin, const Vec2* hits, std::size_t n) {
  n_added_ = n_removed_ = 0;
  const int oc = cell_of(origin);
  if (oc < 0) return;  // the robot is outside the map: its episode is over
  const int ox = oc % nx_, oy = oc / nx_;
  const double rt2 = o_.raytrace_range * o_.raytrace_range, ob2 = o_.obstacle_range * o_.obstacle_range;
  // Clearing: only needed where something is marked.
  if (num_marked_ > 0) {
    // A line depends only on its end cell: consecutive beams ending in the same cell (several
    // per cell at 1081 beams) trace it once.
    int prev_ex = -1, prev_ey = -1;
    bool have_prev = false;
    for (std::size_t k = 0; k < n; ++k) {
      Vec2 e = hits[k];
      const Vec2 d = e - origin;
      const double d2 = dot(d, d);
      if (d2 > rt2) e = origin + (o_.raytrace_range / std::sqrt(d2)) * d;
      const double fx = std::floor(e.x / res_), fy = std::floor(e.y / res_);
      // The end cell's index, kept in int range (the line stops at the grid's edge anyway).
      constexpr double kFar = 1 << 30;
      const int ex = static_cast<int>(std::clamp(fx, -kFar, kFar));
      const int ey = static_cast<int>(std::clamp(fy, -kFar, kFar));
      if (have_prev && ex == prev_ex && ey == prev_ey) continue;
      have_prev = true;
      prev_ex = ex;
      prev_ey = ey;
      // Bresenham from (ox, oy) to (ex, ey).
      const int adx = std::abs(ex - ox), ady = std::abs(ey - oy);
      const int sx = ex > ox ? 1 : -1, sy = ey > oy ? 1 : -1;
      const bool xmajor = adx >= ady;
      const int da = xmajor ? adx : ady, db = xmajor ? ady : adx;
      const bool inside = ex >= 0 && ex < nx_ && ey >= 0 && ey < ny_;  // the whole line is (the grid is convex)
      if (inside) {
        // Offsets: a major-axis step each cell, a minor one when the error passes the major length.
        const std::ptrdiff_t sa = xmajor ? sx : static_cast<std::ptrdiff_t>(sy) * nx_;
        const std::ptrdiff_t sb = xmajor ? static_cast<std::ptrdiff_t>(sy) * nx_ : sx;
        std::ptrdiff_t c = static_cast<std::ptrdiff_t>(oy) * nx_ + ox;
        int err = da / 2;
        for (int s = 0; s <= da; ++s) {
          if (occ_[static_cast<std::size_t>(c)]) clear_cell(static_cast<int>(c));
          c += sa;
          err += db;
          if (err >= da) {
            c += sb;
            err -= da;
          }
        }
        continue;
      }
      int x = ox, y = oy;
      int err = da / 2;
      for (int s = 0; s <= da; ++s) {
        if (x < 0 || x >= nx_ || y < 0 || y >= ny_) break;
        const std::size_t c = static_cast<std::size_t>(y) * nx_ + x;
        if (occ_[c]) clear_cell(static_cast<int>(c));
        if (xmajor) {
          x += sx;
          err += db;
          if (err >= da) { y += sy; err -= da; }
        } else {
          y += sy;
          err += db;
          if (err >= da) { x += sx; err -= da; }
        }
      }
    }
  }
  // Marking.
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 d = hits[k] - origin;
    if (!(dot(d, d) < ob2)) continue;
    const int c = cell_of(hits[k]);
    if (c < 0 || occ_[static_cast<std::size_t>(c)]) continue;
    touch(c);
    occ_[static_cast<std::size_t>(c)] = 1;
    ++num_marked_;
  }
  // Net changes: the neighbourhoods of the new and the cleared marks.
  for (const int c : touched_list_) {
    const std::uint8_t before = touched_[static_cast<std::size_t>(c)] - 1, now = occ_[static_cast<std::size_t>(c)];
    touched_[static_cast<std::size_t>(c)] = 0;
    if (before == now) continue;
    if (now) {
      ++n_added_;
      add_mark(c);
    } else {
      ++n_removed_;
      remove_mark(c);
    }
  }
  touched_list_.clear();
}

}  // namespace iaofc::sim
