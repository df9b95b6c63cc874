#include "iaofc/sim/laser.hpp"


#include <algorithm>
#include <atomic>
#include <ctime>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "iaofc/core/counter_stream.hpp"
#include "iaofc/core/cpu.hpp"
#include "iaofc/core/number_text.hpp"
#include "iaofc/core/pi.hpp"
#include "iaofc/sim/world.hpp"

// AVX2 kernels (next to the baseline ones) on x86-64 with GCC or Clang.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define IAOFC_LASER_AVX2 1
#include <immintrin.h>
#else
#define IAOFC_LASER_AVX2 0
#endif
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace iaofc::sim {
using core::number_text;
namespace {
using core::kDeg;
using core::kPi;
// Bearings come from a polynomial atan2 (error below 1e-5 rad, measured 1.0e-5 in the test),
// so every angular interval is widened by this much: it only decides which beams are tested.
constexpr double kAngleSlack = 1e-4;

// atan(z) for |z| <= 1, minimax polynomial (max error about 1e-5 rad); T: double or lanes of
// doubles (always inlined, so that it is compiled for the kernel that uses it).
template <class T>
inline __attribute__((always_inline)) T atan_unit(T z) {
  // Estrin's scheme (three levels instead of Horner's six: a shorter dependency chain).
  const T z2 = z * z, z4 = z2 * z2, z8 = z4 * z4;
  const T p01 = 0.99997726 + z2 * -0.33262347, p23 = 0.19354346 + z2 * -0.11643287;
  const T p45 = 0.05265332 + z2 * -0.01172120;
  return z * (p01 + z4 * p23 + z8 * p45);
}
// atan2(y, x) to about 1e-5 rad, in [-pi, pi].
inline double fast_atan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  if (ax == 0.0 && ay == 0.0) return 0.0;
  double a = ax >= ay ? atan_unit(ay / ax) : 0.5 * kPi - atan_unit(ax / ay);
  if (x < 0) a = kPi - a;
  return y < 0 ? -a : a;
}

void require(bool ok, const char* name, double value, const char* what) {
  if (!ok) throw std::invalid_argument(std::string(name) + ": must be " + what + ", got " + number_text(value));
}
}  // namespace

LaserScene LaserScene::from_map(const Map& map) {
  LaserScene s;
  s.width = map.width;
  s.height = map.height;
  auto add_outline = [&](const Polygon& p, int id) {
    for (std::size_t k = 0; k < p.size(); ++k) {
      const Vec2 a = p[k], b = p[(k + 1) % p.size()];
      s.ax.push_back(a.x);
      s.ay.push_back(a.y);
      s.bx.push_back(b.x);
      s.by.push_back(b.y);
      s.sid.push_back(id);
    }
  };
  for (std::size_t i = 0; i < map.obstacles.size(); ++i) {
    const Shape& sh = map.obstacles[i];
    if (sh.kind == ShapeKind::Circle) {
      s.cx.push_back(sh.center.x);
      s.cy.push_back(sh.center.y);
      s.cr.push_back(sh.radius);
      s.cid.push_back(static_cast<int>(i));
    } else {
      // A ray from outside a polygon meets its outline first: the outline's edges suffice.
      add_outline(sh.outline(), static_cast<int>(i));
    }
  }
  // A handful of circles gains nothing from an order.
  if (s.cx.size() >= 8 && s.cx.size() <= CircleOrder::kMaxCircles)
    s.circle_order = std::make_shared<const CircleOrder>(s.cx, s.cy, s.cr, s.width, s.height);
  for (const DynamicObstacle& d : map.dynamic) {
    Moving m;
    m.is_circle = d.shape.kind == ShapeKind::Circle;
    m.center = d.shape.center;
    m.radius = d.shape.radius;
    if (!m.is_circle) m.outline = d.shape.outline();
    m.ref = d.shape.reference_point();
    s.moving.push_back(std::move(m));
  }
  return s;
}

CircleOrder::CircleOrder(const std::vector<double>& cx, const std::vector<double>& cy,
                         const std::vector<double>& cr, double width, double height)
    : cx_(cx), cy_(cy), cr_(cr) {
  // At most 1024 square cells: an order is m 16-bit indices, built only for visited cells.
  cell_ = std::max(std::sqrt(width * height / 1024.0), 1e-9);
  nx_ = std::clamp(static_cast<int>(std::ceil(width / cell_)), 1, 1024);
  ny_ = std::clamp(static_cast<int>(std::ceil(height / cell_)), 1, 1024 / nx_);
  const int cells = nx_ * ny_;
  ready_ = std::make_unique<std::atomic<const std::uint16_t*>[]>(static_cast<std::size_t>(cells));
  for (int i = 0; i < cells; ++i) ready_[i].store(nullptr, std::memory_order_relaxed);
  cells_.resize(static_cast<std::size_t>(cells));
}

const std::uint16_t* CircleOrder::from(Vec2 p) const {
  // The sensor may be anywhere (even outside the map): the nearest cell's order serves.
  const int i = std::clamp(static_cast<int>(std::floor(std::clamp(p.x / cell_, -1.0, 2048.0))), 0, nx_ - 1);
  const int j = std::clamp(static_cast<int>(std::floor(std::clamp(p.y / cell_, -1.0, 2048.0))), 0, ny_ - 1);
  const int cell = j * nx_ + i;
  const std::uint16_t* order = ready_[cell].load(std::memory_order_acquire);
  return order != nullptr ? order : build(cell);
}

const std::uint16_t* CircleOrder::build(int cell) const {
  std::lock_guard<std::mutex> lock(build_mutex_);
  if (const std::uint16_t* done = ready_[cell].load(std::memory_order_acquire)) return done;
  const double gx = (cell % nx_ + 0.5) * cell_, gy = (cell / nx_ + 0.5) * cell_;
  const std::size_t m = cx_.size();
  std::vector<std::pair<double, std::uint16_t>> key(m);
  for (std::size_t k = 0; k < m; ++k)
    key[k] = {std::hypot(cx_[k] - gx, cy_[k] - gy) - cr_[k], static_cast<std::uint16_t>(k)};
  std::sort(key.begin(), key.end());
  auto order = std::make_unique<std::uint16_t[]>(m);
  for (std::size_t k = 0; k < m; ++k) order[k] = key[k].second;
  const std::uint16_t* out = order.get();
  cells_[static_cast<std::size_t>(cell)] = std::move(order);
  ready_[cell].store(out, std::memory_order_release);
  return out;
}

LaserScanner::LaserScanner(const RobotConfig& robot) : cfg_(robot.laser) {
  const LaserConfig& c = robot.laser;
  const double radius = robot.radius;
  require(c.beams >= 1 && c.beams <= 100000, "beams", c.beams, "in [1, 100000]");
  require(std::isfinite(c.fov_deg) && c.fov_deg >= 0 && c.fov_deg <= 360, "fov_deg", c.fov_deg, "in [0, 360]");
  require(std::isfinite(c.range) && c.range > 0, "laser_range", c.range, "> 0");
  require(std::isfinite(c.offset) && std::abs(c.offset) < radius, "laser_offset", c.offset,
          "finite and inside the robot (|offset| < radius)");
  require(std::isfinite(c.sector_deg) && c.sector_deg >= 0 && c.sector_deg <= 360, "sector_deg", c.sector_deg,
          "in [0, 360]");
  const int n = c.beams;
  const double fov = c.fov_deg * kDeg;
  // A full circle would put the first and last beam on the same direction: n gaps, not n - 1.
  da_ = n > 1 ? (c.fov_deg >= 360 ? fov / n : fov / (n - 1)) : 0.0;
  a0_ = n > 1 ? -0.5 * fov : 0.0;
  if (c.fov_deg >= 360 && n > 1) a0_ = -kPi;
  ux_.resize(n);
  uy_.resize(n);
  rim_.resize(n);
  for (int k = 0; k < n; ++k) {
    const double a = beam_angle(k);
    ux_[k] = std::cos(a);
    uy_[k] = std::sin(a);
    // Sensor at (offset, 0) in the robot frame: the rim is where |(offset, 0) + t u| = radius.
    const double b = c.offset * ux_[k];
    rim_[k] = -b + std::sqrt(std::max(0.0, b * b - (c.offset * c.offset - radius * radius)));
  }
  // Padding to whole blocks of four beams for the scan's loops: direction (0, 0) meets nothing.
  ux_.resize((static_cast<std::size_t>(n) + 3) & ~std::size_t{3}, 0.0);
  uy_.resize(ux_.size(), 0.0);
  // Behind the sensor a field of view under 360 degrees leaves a blind cone of half-angle
  // (360 - fov) / 2 - a margin; obstacles wholly inside it are skipped without a bearing.
  const double blind_half = 0.5 * (2 * kPi - fov) - 0.01;
  blind_ = n > 1 && blind_half > 0.05;
  blind_tan_ = blind_ ? std::tan(std::min(blind_half, 0.5 * kPi - 0.01)) : 0.0;
  blind_sec_ = blind_ ? 1.0 / std::cos(std::min(blind_half, 0.5 * kPi - 0.01)) : 0.0;
  idbuf_.reserve(static_cast<std::size_t>(n));
  // Sectors: beams within half a sector of each ray direction (at least the nearest beam).
  const double side = robot.ray_angle_deg * kDeg;
  const double half = 0.5 * (c.sector_deg > 0 ? c.sector_deg : robot.ray_angle_deg) * kDeg;
  const double centres[kNumRays] = {side, 0.0, -side};
  for (int i = 0; i < kNumRays; ++i) {
    int lo = n, hi = -1, nearest = 0;
    for (int k = 0; k < n; ++k) {
      const double off = std::abs(wrap_angle(beam_angle(k) - centres[i]));
      if (off <= half + 1e-12) {
        lo = std::min(lo, k);
        hi = std::max(hi, k);
      }
      if (off < std::abs(wrap_angle(beam_angle(nearest) - centres[i]))) nearest = k;
    }
    if (hi < lo) lo = hi = nearest;
    sector_lo_[i] = lo;
    sector_hi_[i] = hi;
  }
}

RayReadings LaserScanner::sectors(const LaserScan& scan, double ray_range) const {
  RayReadings r;
  for (int i = 0; i < kNumRays; ++i) {
    double m = 1.0;
    int who = kNoObstacle;
    for (int k = sector_lo_[i]; k <= sector_hi_[i]; ++k) {
      if (scan.obstacle[k] == kNoObstacle) continue;
      const double v = std::clamp((scan.range[k] - rim_[k]) / ray_range, 0.0, 1.0);
      if (v < m || (who == kNoObstacle && v <= m)) {
        m = v;
        who = v < 1.0 ? scan.obstacle[k] : kNoObstacle;
      }
    }
    r.range[i] = m;
    r.obstacle[i] = who;
  }
  return r;
}

namespace {
// The kernels' arguments (laser_kernels.inc).
struct ScanFrame {
  double ox, oy, c, s;  // sensor origin, cos / sin of the heading
  double range;
  int beams;
  double a0, inv_da;
  bool blind;
  double blind_tan, blind_sec;
};

// What a scan's static circles need: the scene's circles and the order to visit them in
// (null: map order) in, per circle in that order out its sensor-frame centre, its power
// cc = d^2 - r^2, its radius (or a mark: every beam, none), its radius plus a rounding margin, its obstacle id and up to two ranges of
// beams [K0, K1], [K2, K3] (empty when K1 < K0). Outputs hold whole blocks of four circles.
struct CircleArgs {
  std::size_t m;
  const double *cx, *cy, *cr;
  const int* id;
  const std::uint16_t* order;
  double *x, *y, *cc, *radius, *reach;
  int *ids;
  // out: the casts to do, per range of beams: the circle (its place in the order), its first
  // block's first beam and last block's last beam.
  int *job_slot, *job_first, *job_end;
};

// For each mask of eight lanes, the set lanes in order (then zeros): the jobs' compaction.
struct CompactLanes {
  unsigned char lanes[256][8];
  constexpr CompactLanes() : lanes() {
    for (int m = 0; m < 256; ++m) {
      int n = 0;
      for (int q = 0; q < 8; ++q)
        if (m >> q & 1) lanes[m][n++] = static_cast<unsigned char>(q);
    }
  }
};
constexpr CompactLanes kCompactLanesTable;
constexpr const unsigned char (&kCompactLanes)[256][8] = kCompactLanesTable.lanes;

// The map boundary's four walls as cast_walls (laser_kernels.inc) sees them: per wall its
// distance p, its normal (sx, sy) in the sensor frame and whether it is within the range; per
// run of whole blocks of four beams the one wall all its beams meet first (elsewhere both
// axes are tested).
struct WallArgs {
  int n4;  // beams, padded to a multiple of four
  double p[4], sx[4], sy[4];
  bool active[4];
  int runs;
  int run_first[8], run_end[8], run_wall[8];
};
// A block is given one wall only when its beams are at least this far (radians) inside the
// wall's sector, as seen by fast_atan2 (error 1e-5): then, along them, the other axis's wall
// is farther by a factor of at least 1 + 2 * (kWallGuard - 1e-5), far above rounding.
constexpr double kWallGuard = 2e-3;
}  // namespace

// The kernels, once per instruction set (see laser_kernels.inc): baseline::circles / walls
// on two lanes, avx2::circles / walls on four, compiled for AVX2 and run only where the CPU
// has it (use_avx2).
namespace {
namespace baseline {
#define IAOFC_LASER_LANES 2
#include "iaofc/sim/laser_kernels.inc"
#undef IAOFC_LASER_LANES
}  // namespace baseline
}  // namespace
#if IAOFC_LASER_AVX2
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif
namespace {
namespace avx2 {
#define IAOFC_LASER_LANES 4
#include "iaofc/sim/laser_kernels.inc"
#undef IAOFC_LASER_LANES
}  // namespace avx2
}  // namespace
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
#else
// No AVX2 kernels here (use_avx2() is false): the baseline ones under the same names.
namespace {
namespace avx2 = baseline;
}
#endif

namespace {
std::atomic<bool> g_force_baseline{false};
bool use_avx2() {
#if IAOFC_LASER_AVX2
  return core::cpu_has_avx2() && !g_force_baseline.load(std::memory_order_relaxed);
#else
  return false;
#endif
}

}  // namespace

const char* laser_kernels() { return use_avx2() ? "avx2" : "baseline"; }
void force_baseline_laser_kernels(bool on) { g_force_baseline.store(on, std::memory_order_relaxed); }

void LaserScanner::CircleWork::resize(std::size_t m) {
  const std::size_t m8 = (m + 7) & ~std::size_t{7};  // whole blocks of eight circles (the float lanes)
  for (auto* v : {&x, &y, &cc, &radius, &reach}) v->resize(m8);
  id.resize(m8);
  for (auto* v : {&job_slot, &job_first, &job_end}) v->resize(2 * m8 + 8);  // two ranges per circle, and a block
}

void LaserScanner::scan(const LaserScene& sc, const World& world, const Pose& q, LaserScan& out) const {
  // A non-finite pose would give a scan of garbage (no NaN reaches Box2D here, but none
  // should reach the caller either).
  if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.theta))
    throw std::invalid_argument("scan: pose must be finite, got [" + number_text(q.x) + ", " + number_text(q.y) +
                                ", " + number_text(q.theta) + "]");
  const int n = cfg_.beams;
  const double R = cfg_.range;
  const double c = std::cos(q.theta), s = std::sin(q.theta);
  const Vec2 o{q.x + cfg_.offset * c, q.y + cfg_.offset * s};
  out.origin = o;
  out.heading = q.theta;
  // range and the ids are padded to whole blocks of four beams while casting (cast_circles).
  const std::size_t n4 = ux_.size();
  out.range.assign(n4, R);
  out.obstacle.resize(static_cast<std::size_t>(n));
  idbuf_.assign(n4, static_cast<double>(kNoObstacle));
  double* best = out.range.data();
  const double lo_fov = a0_, hi_fov = a0_ + (n - 1) * da_;
  const double inv_da = da_ > 0 ? 1.0 / da_ : 0.0;
  // Beams [k0, k1] an angular interval [lo, hi] (sensor frame, hi - lo < 2 pi) can cover,
  // for each of its copies shifted by -2pi, 0, +2pi; calls f(k0, k1).
  auto for_beams = [&](double lo, double hi, auto&& f) {
    if (n == 1) {
      for (double sh : {-2 * kPi, 0.0, 2 * kPi})
        if (lo + sh <= 0.0 && 0.0 <= hi + sh) {
          f(0, 0);
          return;
        }
      return;
    }
    for (double sh : {-2 * kPi, 0.0, 2 * kPi}) {
      const double l = lo + sh, h = hi + sh;
      if (h < lo_fov || l > hi_fov) continue;
      const int k0 = std::max(0, static_cast<int>(std::ceil((l - a0_) * inv_da)));
      const int k1 = std::min(n - 1, static_cast<int>(std::floor((h - a0_) * inv_da)));
      if (k0 <= k1) f(k0, k1);
    }
  };
  // A circle (centre relative to the sensor, in the sensor frame): exact ray-circle
  // intersection on the beams its interval covers. Branch-free inner loop (ids kept as
  // doubles while casting so that the loop vectorises).
  double* fid = idbuf_.data();
  auto circle = [&](double x, double y, double r, double oid) {
    const double d2 = x * x + y * y;
    const double cc = d2 - r * r;  // < 0: the sensor is inside
    auto cast = [&](int k0, int k1) {
      for (int k = k0; k <= k1; ++k) {
        const double b = x * ux_[k] + y * uy_[k];
        const double disc = b * b - cc;
        const double t = cc <= 0 ? 0.0 : b - std::sqrt(std::max(disc, 0.0));
        const bool hit = disc >= 0 && t >= 0 && t < best[k];
        best[k] = hit ? t : best[k];
        fid[k] = hit ? oid : fid[k];
      }
    };
    if (cc <= 0 || r * r >= 0.49 * d2) {  // inside or close: a wide interval, test every beam (rare)
      cast(0, n - 1);
      return;
    }
    if (cc > (R + r) * (R + r) - r * r) return;  // beyond the range (d - r > R)
    if (x < 0 && blind_ && -x * blind_tan_ - std::abs(y) >= r * blind_sec_) return;  // in the blind cone behind
    const double half = r / std::sqrt(cc) + kAngleSlack;  // tan(asin(r / d)) >= asin(r / d)
    const double phi = fast_atan2(y, x);
    for_beams(phi - half, phi + half, cast);
  };
  // A segment (endpoints relative to the sensor, sensor frame).
  auto segment = [&](double px, double py, double qx, double qy, double oid) {
    const double ex = qx - px, ey = qy - py;
    const double pe = px * ey - py * ex;  // cross(p, e)
    auto cast = [&](int k0, int k1) {
      for (int k = k0; k <= k1; ++k) {
        const double den = ux_[k] * ey - uy_[k] * ex;  // cross(u, e)
        if (den == 0.0) continue;
        const double t = pe / den;
        const double u = (px * uy_[k] - py * ux_[k]) / den;  // cross(p, u) / cross(u, e)
        if (t >= 0 && u >= 0 && u <= 1 && t < best[k]) {
          best[k] = t;
          fid[k] = oid;
        }
      }
    };
    const double pa = fast_atan2(py, px), qa = fast_atan2(qy, qx);
    double span = qa - pa;
    if (span > kPi) span -= 2 * kPi;
    if (span < -kPi) span += 2 * kPi;
    // Nearly through the sensor: the arc is close to pi either way, test every beam.
    if (std::abs(std::abs(span) - kPi) < 1e-3) {
      cast(0, n - 1);
      return;
    }
    const double lo = std::min(pa, pa + span) - kAngleSlack, hi = std::max(pa, pa + span) + kAngleSlack;
    for_beams(lo, hi, cast);
  };
  auto to_sensor = [&](double x, double y, double& rx, double& ry) {
    const double dx = x - o.x, dy = y - o.y;
    rx = c * dx + s * dy;
    ry = -s * dx + c * dy;
  };
  // The static circles (most of a BARN scan): their beam ranges, then the casts.
  const ScanFrame frame{o.x, o.y, c, s, R, n, a0_, inv_da, blind_, blind_tan_, blind_sec_};
  const bool wide = use_avx2();
  {
    CircleWork& w = circles_;
    const std::size_t m = sc.cx.size();
    w.resize(m);
    const std::uint16_t* order = sc.circle_order ? sc.circle_order->from(o) : nullptr;
    const CircleArgs args{m,          sc.cx.data(),    sc.cy.data(), sc.cr.data(), sc.cid.data(), order,
                          w.x.data(), w.y.data(),      w.cc.data(),  w.radius.data(), w.reach.data(), w.id.data(),  w.job_slot.data(), w.job_first.data(), w.job_end.data()};
    (wide ? avx2::circles : baseline::circles)(frame, args, ux_.data(), uy_.data(), best, fid);
  }
  for (std::size_t i = 0; i < sc.ax.size(); ++i) {
    double px, py, qx, qy;
    to_sensor(sc.ax[i], sc.ay[i], px, py);
    to_sensor(sc.bx[i], sc.by[i], qx, qy);
    segment(px, py, qx, qy, static_cast<double>(sc.sid[i]));
  }
  for (std::size_t j = 0; j < sc.moving.size(); ++j) {
    const LaserScene::Moving& m = sc.moving[j];
    const Pose p = world.dynamic_pose(j);
    const Vec2 disp{p.x - m.ref.x, p.y - m.ref.y};
    const int oid = kDynamicIdBase + static_cast<int>(j);
    if (m.is_circle) {
      double x, y;
      to_sensor(m.center.x + disp.x, m.center.y + disp.y, x, y);
      circle(x, y, m.radius, static_cast<double>(oid));
    } else {
      for (std::size_t k = 0; k < m.outline.size(); ++k) {
        const Vec2 a = m.outline[k] + disp, b = m.outline[(k + 1) % m.outline.size()] + disp;
        double px, py, qx, qy;
        to_sensor(a.x, a.y, px, py);
        to_sensor(b.x, b.y, qx, qy);
        segment(px, py, qx, qy, static_cast<double>(oid));
      }
    }
  }
  // The map boundary last (seen from inside): see cast_walls.
  {
    const double walls[4][3] = {{1, 0, sc.width - o.x}, {-1, 0, o.x}, {0, 1, sc.height - o.y}, {0, -1, o.y}};
    WallArgs a;
    a.n4 = static_cast<int>(n4);
    for (int w = 0; w < 4; ++w) {
      const double nx = walls[w][0], ny = walls[w][1];
      a.p[w] = std::max(0.0, walls[w][2]);
      a.active[w] = a.p[w] < R;
      a.sx[w] = c * nx + s * ny;  // the wall's normal in the sensor frame
      a.sy[w] = -s * nx + c * ny;
    }
    const WallRuns runs = wall_runs(sc, o, c, s);
    a.runs = runs.count;
    for (int r = 0; r < runs.count; ++r) {
      a.run_first[r] = runs.first[r];
      a.run_end[r] = runs.end[r];
      a.run_wall[r] = runs.wall[r];
    }
    (wide ? avx2::walls : baseline::walls)(a, ux_.data(), uy_.data(), best, fid);
  }
  for (int k = 0; k < n; ++k) out.obstacle[k] = static_cast<int>(fid[k]);
  out.range.resize(static_cast<std::size_t>(n));
}

LaserScanner::WallRuns LaserScanner::wall_runs(const LaserScene& sc, Vec2 o, double c, double s) const {
  WallRuns out;
  const int n = cfg_.beams;
  const int n4 = static_cast<int>(ux_.size());
  // From strictly inside the map only (on or outside it a wall can be at distance 0).
  if (n < 2 || !(o.x > 0 && o.x < sc.width && o.y > 0 && o.y < sc.height)) return out;
  // Seen from inside, the corners (W, 0), (W, H), (0, H), (0, 0) split the directions into
  // four sectors of less than pi each, counter-clockwise: +x, +y, -x, -y.
  const double corner_x[4] = {sc.width, sc.width, 0.0, 0.0}, corner_y[4] = {0.0, sc.height, sc.height, 0.0};
  const int wall_of_sector[4] = {0, 2, 1, 3};
  double phi[4];
  for (int i = 0; i < 4; ++i) {
    const double dx = corner_x[i] - o.x, dy = corner_y[i] - o.y;
    phi[i] = fast_atan2(-s * dx + c * dy, c * dx + s * dy);
  }
  const double inv_da = 1.0 / da_;
  for (int i = 0; i < 4; ++i) {
    double lo = phi[i], hi = phi[(i + 1) % 4];
    if (hi <= lo) hi += 2 * kPi;
    lo += kWallGuard;
    hi -= kWallGuard;
    if (hi <= lo) continue;
    for (double sh : {-2 * kPi, 0.0, 2 * kPi}) {
      const double k0 = std::ceil((lo + sh - a0_) * inv_da), k1 = std::floor((hi + sh - a0_) * inv_da);
      if (k1 < 0 || k0 > n - 1 || k0 > k1) continue;
      // The blocks wholly inside [k0, k1] (the padding beams after n - 1 meet nothing).
      const int first = (std::max(0, static_cast<int>(k0)) + 3) & ~3;
      const int end = k1 >= n - 1 ? n4 : (static_cast<int>(k1) + 1) & ~3;
      if (first >= end) continue;
      // In order of first (the sectors' beam ranges are disjoint).
      int r = out.count++;
      for (; r > 0 && out.first[r - 1] > first; --r) {
        out.first[r] = out.first[r - 1];
        out.end[r] = out.end[r - 1];
        out.wall[r] = out.wall[r - 1];
      }
      out.first[r] = first;
      out.end[r] = end;
      out.wall[r] = wall_of_sector[i];
    }
  }
  return out;
}

void LaserScanner::hit_points(LaserScan& out) const {
  // Branch-free compaction: every beam writes its point, only returns advance the count.
  const std::size_t n = static_cast<std::size_t>(cfg_.beams);
  out.points.resize(n);
  const double c = std::cos(out.heading), s = std::sin(out.heading);
  const double* range = out.range.data();
  const int* obstacle = out.obstacle.data();
  Vec2* pts = out.points.data();
  std::size_t m = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double wx = c * ux_[k] - s * uy_[k], wy = s * ux_[k] + c * uy_[k];
    pts[m] = {out.origin.x + range[k] * wx, out.origin.y + range[k] * wy};
    m += obstacle[k] != kNoObstacle ? 1 : 0;
  }
  out.points.resize(m);
}

namespace {
// ln(x) for x > 0 normal, in float (relative error about 1e-7): x = m 2^e with m in
// [sqrt(1/2), sqrt(2)), ln(m) from the series of atanh((m - 1) / (m + 1)). Branch-free.
inline float ln_float(float x) {
  std::uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  // Shift the mantissa's range so that m lands in [sqrt(1/2), sqrt(2)).
  const std::uint32_t adj = bits + (0x3f800000u - 0x3f3504f3u);
  const int e = static_cast<int>(adj >> 23) - 127;
  const std::uint32_t mb = (adj & 0x007fffffu) + 0x3f3504f3u;
  float m;
  std::memcpy(&m, &mb, sizeof m);
  const float z = (m - 1.0f) / (m + 1.0f), z2 = z * z;
  const float series = z * (2.0f + z2 * (0.666666667f + z2 * (0.4f + z2 * (0.285714286f + z2 * 0.222222222f))));
  return static_cast<float>(e) * 0.693147181f + series;
}

// (cos, sin)(2 pi v) for v in [0, 1], in float (absolute error about 1e-7): v = q / 4 + f
// with |f| <= 1/8, minimax-style Taylor polynomials on [-pi/4, pi/4], then the quadrant q.
inline void cos_sin_turn(float v, float& co, float& si) {
  const float q = static_cast<float>(static_cast<int>(4.0f * v + 0.5f));
  const float a = (v - 0.25f * q) * 6.28318531f, a2 = a * a;
  const float s = a * (1.0f + a2 * (-1.0f / 6 + a2 * (1.0f / 120 + a2 * (-1.0f / 5040 + a2 * (1.0f / 362880)))));
  const float c = 1.0f + a2 * (-0.5f + a2 * (1.0f / 24 + a2 * (-1.0f / 720 + a2 * (1.0f / 40320 + a2 * (-1.0f / 3628800)))));
  // Rotate by q quarter turns: (c, s) -> (-s, c) -> (-c, -s) -> (s, -c).
  const int qi = static_cast<int>(q);
  const float odd = static_cast<float>(qi & 1), flip = 1.0f - static_cast<float>(qi & 2);
  co = flip * (c + odd * (-s - c));
  si = flip * (s + odd * (c - s));
}
}  // namespace

void laser_noise_draws(std::uint64_t seed, std::uint64_t step, int beams, float* __restrict gauss,
                       double* __restrict keep_u) {
  const std::uint32_t k0 = static_cast<std::uint32_t>(seed), k1 = static_cast<std::uint32_t>(seed >> 32);
  const std::uint32_t s0 = static_cast<std::uint32_t>(step), s1 = static_cast<std::uint32_t>(step >> 32);
  constexpr double kInv = 1.0 / 4294967296.0;
  constexpr float kInvF = 1.0f / 4294967296.0f;
  const int pairs = (beams + 1) / 2;
  for (int j = 0; j < pairs; ++j) {
    std::uint32_t u[4];
    core::philox4x32_block(s0, s1, static_cast<std::uint32_t>(j), 0x4c535232u /* "LSR2" */, k0, k1, u);
    // Box-Muller, both outputs: radius from word 0, angle from word 1, each from its top 24
    // bits (exact in float); (w + 0.5) / 2^24 is in (0, 1], so the log is finite and the
    // largest |g| is sqrt(2 ln 2^25) = 5.9 (beyond it the normal has mass 4e-9).
    const float r = std::sqrt(-2.0f * ln_float((static_cast<float>(u[0] >> 8) + 0.5f) * (kInvF * 256.0f)));
    float co, si;
    cos_sin_turn(static_cast<float>(u[1] >> 8) * (kInvF * 256.0f), co, si);
    gauss[2 * j] = r * co;
    gauss[2 * j + 1] = r * si;
    keep_u[2 * j] = (u[2] + 0.5) * kInv;
    keep_u[2 * j + 1] = (u[3] + 0.5) * kInv;
  }
}

void LaserScanner::apply_noise(LaserScan& out, double sigma_range, double dropout, std::uint64_t seed,
                               std::uint64_t step) const {
  if (!(sigma_range > 0.0 || dropout > 0.0)) return;
  const int n = cfg_.beams;
  gauss_.resize(static_cast<std::size_t>(n + 1));  // whole pairs
  drop_u_.resize(static_cast<std::size_t>(n + 1));
  laser_noise_draws(seed, step, n, gauss_.data(), drop_u_.data());
  const double R = cfg_.range;
  const double sig = sigma_range > 0.0 ? sigma_range : 0.0;
  double* range = out.range.data();
  int* obstacle = out.obstacle.data();
  for (int k = 0; k < n; ++k) {
    const bool dropped = drop_u_[k] < dropout;
    const bool hit = obstacle[k] != kNoObstacle;
    const double noisy = std::clamp(range[k] + sig * static_cast<double>(gauss_[k]), 0.0, R);
    range[k] = dropped ? R : (hit ? noisy : range[k]);
    obstacle[k] = dropped ? kNoObstacle : obstacle[k];
  }
}

namespace {
// CPU time of this thread: on a shared machine, wall time would count other processes.
double thread_cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
template <class F>
double best_pass(const std::vector<Pose>& poses, int repeats, F&& f) {
  double best = HUGE_VAL;
  for (int r = 0; r < std::max(1, repeats); ++r) {
    const double t0 = thread_cpu_seconds();
    for (const Pose& q : poses) f(q);
    best = std::min(best, thread_cpu_seconds() - t0);
  }
  return poses.empty() ? 0.0 : best / static_cast<double>(poses.size());
}
}  // namespace

double time_scans(const World& world, const RobotConfig& robot, const std::vector<Pose>& poses, int repeats) {
  const LaserScanner scanner(robot);
  LaserScan s;
  volatile double sink = 0;
  const double t = best_pass(poses, repeats, [&](const Pose& q) {
    scanner.scan(world.laser_scene(), world, q, s);
    sink = sink + s.range[0];
  });
  return t;
}

double time_box2d_scans(const World& world, const RobotConfig& robot, const std::vector<Pose>& poses, int repeats) {
  const LaserScanner scanner(robot);
  volatile double sink = 0;
  const double t = best_pass(poses, repeats, [&](const Pose& q) {
    const double c = std::cos(q.theta), s = std::sin(q.theta);
    const Vec2 o{q.x + robot.laser.offset * c, q.y + robot.laser.offset * s};
    double acc = 0;
    for (int k = 0; k < scanner.beams(); ++k) acc += world.cast_ray(o, q.theta + scanner.beam_angle(k), robot.laser.range).distance;
    sink = sink + acc;
  });
  return t;
}

}  // namespace iaofc::sim
