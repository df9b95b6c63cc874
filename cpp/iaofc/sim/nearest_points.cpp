#include "iaofc/sim/nearest_points.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "iaofc/core/cpu.hpp"

namespace iaofc::sim {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// nearest_d2 on lanes of doubles D (GCC / Clang vector extensions), two blocks at a time.
// Each squared distance is the scalar formula's (no FMA contraction in this file), and a
// minimum does not depend on the order (squared distances are never NaN or -0), so every
// lane count gives a plain loop's bits. Inlined into a baseline copy (two lanes) and an
// AVX2 copy (four).
template <class D>
inline __attribute__((always_inline)) double nearest_d2_lanes(const double* xs, const double* ys, std::size_t n8,
                                                              double x, double y) {
  constexpr std::size_t W = sizeof(D) / sizeof(double);
  static_assert(2 * W <= 8, "blocks of 8 points hold whole pairs of lanes");
  D m0 = D{} + kInf, m1 = m0;
  for (std::size_t i = 0; i < n8; i += 2 * W) {
    D px0, py0, px1, py1;
    std::memcpy(&px0, xs + i, sizeof(D));
    std::memcpy(&py0, ys + i, sizeof(D));
    std::memcpy(&px1, xs + i + W, sizeof(D));
    std::memcpy(&py1, ys + i + W, sizeof(D));
    const D dx0 = px0 - x, dy0 = py0 - y, dx1 = px1 - x, dy1 = py1 - y;
    const D d0 = dx0 * dx0 + dy0 * dy0, d1 = dx1 * dx1 + dy1 * dy1;
    m0 = d0 < m0 ? d0 : m0;
    m1 = d1 < m1 ? d1 : m1;
  }
  m0 = m1 < m0 ? m1 : m0;
  double m = m0[0];
  for (std::size_t q = 1; q < W; ++q) m = m0[q] < m ? m0[q] : m;
  return m;
}
typedef double D2 __attribute__((vector_size(16)));

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
typedef double D4 __attribute__((vector_size(32)));
__attribute__((target("avx2"))) double nearest_d2_avx2(const double* xs, const double* ys, std::size_t n8, double x,
                                                       double y) {
  return nearest_d2_lanes<D4>(xs, ys, n8, x, y);
}
#endif

NearestPoints::Kernel choose_kernel() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  return core::cpu_has_avx2() ? nearest_d2_avx2 : nearest_d2_baseline;
#else
  return nearest_d2_baseline;
#endif
}

// Pads xs, ys with +inf to a multiple of 8 (within their capacity: see reserve).
void pad8(std::vector<double>& xs, std::vector<double>& ys) {
  while (xs.size() % 8 != 0) {
    xs.push_back(kInf);
    ys.push_back(kInf);
  }
}
constexpr int kMaxSide = 64;      // cells per row at most
constexpr int kNotBuilt = -1;     // first_: the cell's list is not built yet
constexpr int kEveryPoint = -2;   // first_: the lists' room is used up, scan every point
}  // namespace

double nearest_d2_baseline(const double* xs, const double* ys, std::size_t n8, double x, double y) {
  return nearest_d2_lanes<D2>(xs, ys, n8, x, y);
}
double nearest_d2(const double* xs, const double* ys, std::size_t n8, double x, double y) {
  return choose_kernel()(xs, ys, n8, x, y);
}

NearestPoints::NearestPoints() : kernel_(choose_kernel()) {}

void NearestPoints::reserve(std::size_t points) {
  const std::size_t n8 = (points + 7) & ~std::size_t{7};
  x_.reserve(n8);
  y_.reserve(n8);
  // Room for the lists of kListRoom cells of every point (most lists are a fraction of the
  // points, so many more cells fit); cells beyond it scan every point.
  lx_.reserve(kListRoom * n8);
  ly_.reserve(kListRoom * n8);
  first_.reserve(kMaxSide * kMaxSide);
  count_.reserve(kMaxSide * kMaxSide);
}

void NearestPoints::reset(const std::vector<Vec2>& points, Vec2 centre, double extent, double cell, double cutoff) {
  n_ = points.size();
  x_.clear();
  y_.clear();
  for (const Vec2& p : points) {
    x_.push_back(p.x);
    y_.push_back(p.y);
  }
  pad8(x_, y_);
  n8_ = x_.size();
  // A region many cells wide gets larger cells; a bad region, none (every query scans all).
  const bool ok = std::isfinite(extent) && extent > 0 && std::isfinite(cell) && cell > 0 && std::isfinite(centre.x) &&
                  std::isfinite(centre.y);
  cell_ = ok ? std::max(cell, 2.0 * extent / kMaxSide) : 1.0;
  side_ = ok ? std::clamp(static_cast<int>(std::ceil(2.0 * extent / cell_)), 1, kMaxSide) : 0;
  inv_cell_ = 1.0 / cell_;
  x0_ = ok ? centre.x - extent : 0.0;
  y0_ = ok ? centre.y - extent : 0.0;
  // Every query mapped to a cell is within this of the cell's centre (the rounding of its
  // cell index is covered many times over).
  half_diag_ = (0.5 * std::sqrt(2.0) * cell_) * (1.0 + 1e-9) +
               1e-12 * (1.0 + (ok ? extent : 0.0) + std::abs(x0_) + std::abs(y0_));
  cutoff_ = cutoff;
  const std::size_t cells = static_cast<std::size_t>(side_) * static_cast<std::size_t>(side_);
  first_.assign(cells, kNotBuilt);
  count_.assign(cells, 0);
  lx_.clear();
  ly_.clear();
}

void NearestPoints::build(std::size_t cell) {
  if (lx_.size() + n8_ > lx_.capacity()) {  // no room left: never allocate here
    first_[cell] = kEveryPoint;
    return;
  }
  const double cx = x0_ + (static_cast<double>(cell % side_) + 0.5) * cell_;
  const double cy = y0_ + (static_cast<double>(cell / side_) + 0.5) * cell_;
  // Some point is within u of every query in the cell (its distance from the centre plus
  // half the diagonal), so a query's nearest point is within u of the query and within
  // u + half_diag of the centre; beyond the cutoff nothing needs to be exact.
  const double u = std::sqrt(kernel_(x_.data(), y_.data(), n8_, cx, cy)) + half_diag_;
  const double bound = (std::min(u, cutoff_) + half_diag_) * (1.0 + 1e-9) + 1e-12;
  const double bound2 = bound * bound;
  // Branch-free: every point is written, only those within the bound advance the list.
  const std::size_t first = lx_.size();
  first_[cell] = static_cast<int>(first);
  lx_.resize(first + n8_);  // within the capacity (checked above)
  ly_.resize(first + n8_);
  double *lx = lx_.data() + first, *ly = ly_.data() + first;
  std::size_t m = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    const double dx = x_[i] - cx, dy = y_[i] - cy;
    lx[m] = x_[i];
    ly[m] = y_[i];
    m += dx * dx + dy * dy <= bound2 ? 1 : 0;
  }
  lx_.resize(first + m);
  ly_.resize(first + m);
  pad8(lx_, ly_);
  count_[cell] = static_cast<int>(lx_.size()) - first_[cell];
}

double NearestPoints::d2(double x, double y) {
  const double fx = (x - x0_) * inv_cell_, fy = (y - y0_) * inv_cell_;
  if (!(fx >= 0 && fx < side_ && fy >= 0 && fy < side_)) return kernel_(x_.data(), y_.data(), n8_, x, y);
  const std::size_t cell = static_cast<std::size_t>(fy) * static_cast<std::size_t>(side_) + static_cast<std::size_t>(fx);
  if (first_[cell] == kNotBuilt) build(cell);
  if (first_[cell] == kEveryPoint) return kernel_(x_.data(), y_.data(), n8_, x, y);
  const std::size_t f = static_cast<std::size_t>(first_[cell]);
  return kernel_(lx_.data() + f, ly_.data() + f, static_cast<std::size_t>(count_[cell]), x, y);
}

}  // namespace iaofc::sim
