// The scan sensor: an analytic, double-precision cast of many beams at once against the
// map's static circles and polygon / rectangle edges, its boundary and the moving obstacles
// at their current pose. Not Box2D ray casts: each obstacle is projected once onto the beams
// it can cover (its angular interval seen from the sensor, a conservative superset) and
// intersected exactly with those beams only, so a scan costs about the beams each obstacle
// covers, not beams x obstacles.
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "iaofc/sim/geometry.hpp"
#include "iaofc/sim/map.hpp"
#include "iaofc/sim/robot.hpp"
#include "iaofc/sim/sensors.hpp"

namespace iaofc::sim {

class World;

// The static circles in near-to-far order from each cell of a grid over the map (nearest
// surface from the cell's centre first), so that a scan's nearer circles take the beams first
// and the farther ones' blocks are mostly skipped. Each cell's order is built on the first
// scan from it (about m log m), under a lock, and published atomically: one CircleOrder may
// be used by any number of threads.
class CircleOrder {
 public:
  CircleOrder(const std::vector<double>& cx, const std::vector<double>& cy, const std::vector<double>& cr,
              double width, double height);
  // The order from the cell of p (clamped to the grid): m indices into the circles.
  const std::uint16_t* from(Vec2 p) const;
  // Most circles an order is kept for (indices are 16-bit); beyond, scans keep map order.
  static constexpr std::size_t kMaxCircles = 65535;

 private:
  const std::uint16_t* build(int cell) const;
  std::vector<double> cx_, cy_, cr_;
  double cell_ = 1.0;
  int nx_ = 1, ny_ = 1;
  mutable std::unique_ptr<std::atomic<const std::uint16_t*>[]> ready_;
  mutable std::vector<std::unique_ptr<std::uint16_t[]>> cells_;
  mutable std::mutex build_mutex_;
};

// The static part of a map as the scanner sees it (built once per World).
struct LaserScene {
  // Circles: centre, radius, obstacle id.
  std::vector<double> cx, cy, cr;
  std::vector<int> cid;
  // Near-to-far orders of the circles (null: too few or too many circles, map order).
  std::shared_ptr<const CircleOrder> circle_order;
  // Segments (polygon and rectangle edges): endpoints, obstacle id.
  std::vector<double> ax, ay, bx, by;
  std::vector<int> sid;
  double width = 0.0, height = 0.0;
  // Moving obstacles: base shape (circle or outline) and its reference point at t = 0.
  struct Moving {
    bool is_circle = false;
    Vec2 center;
    double radius = 0.0;
    Polygon outline;
    Vec2 ref;
  };
  std::vector<Moving> moving;
  static LaserScene from_map(const Map& map);
};

// One scan: per beam the distance from the sensor (config.range on a miss) and the obstacle
// hit (ids as in sensors.hpp; kNoObstacle on a miss), and (LaserScanner::hit_points) the hit
// points of the returns in the world frame.
struct LaserScan {
  std::vector<double> range;
  std::vector<int> obstacle;
  std::vector<Vec2> points;
  Vec2 origin;
  double heading = 0.0;
};

// Beam geometry for one LaserConfig (and robot radius): the beam directions in the sensor
// frame and, per beam, how far the robot's rim is along it (so readings are from the rim,
// like the three rays). Build once per configuration; scan() allocates nothing once `out`
// has been used for a scan of this many beams, except the first scan from a cell of the
// scene's CircleOrder, which builds that cell's order. One scanner per thread (it keeps
// per-scan workspace); many may scan one scene at once.
class LaserScanner {
 public:
  LaserScanner() = default;
  // robot.laser's beams; sectors from robot.ray_angle_deg. Throws std::invalid_argument
  // naming a bad option (beams, fov_deg, laser_range, laser_offset, sector_deg).
  explicit LaserScanner(const RobotConfig& robot);
  const LaserConfig& config() const { return cfg_; }
  int beams() const { return cfg_.beams; }
  double beam_angle(int k) const { return a0_ + k * da_; }  // sensor frame, radians
  double rim(int k) const { return rim_[static_cast<std::size_t>(k)]; }

  // The noiseless scan from pose q (the sensor at q + offset along the heading) against the
  // scene and the world's moving obstacles at their current pose. Throws
  // std::invalid_argument for a non-finite pose.
  void scan(const LaserScene& scene, const World& world, const Pose& q, LaserScan& out) const;
  // Per-beam noise of (seed, step, beam) (laser_noise_draws): a dropped beam reads a miss;
  // otherwise a beam that returned gets sigma_range * N(0, 1) added (clipped to [0, range]).
  void apply_noise(LaserScan& out, double sigma_range, double dropout, std::uint64_t seed,
                   std::uint64_t step) const;
  // out.points = the world-frame hit points of the beams that returned (after any noise).
  void hit_points(LaserScan& out) const;
  // The fuzzy controller's three readings (RayReadings order): per sector the minimum over
  // its beams of (range - rim) / ray_range, clipped to [0, 1] (a miss reads 1), and the
  // obstacle of that beam.
  RayReadings sectors(const LaserScan& scan, double ray_range) const;

 private:
  LaserConfig cfg_;
  double a0_ = 0.0, da_ = 0.0;
  std::vector<double> ux_, uy_, rim_;  // sensor-frame directions (padded, see scan), rim distance per beam
  int sector_lo_[kNumRays] = {0, 0, 0}, sector_hi_[kNumRays] = {0, 0, 0};
  bool blind_ = false;
  double blind_tan_ = 0.0, blind_sec_ = 0.0;
  mutable std::vector<double> idbuf_;  // per-scan workspace (one scanner per thread)
  // The runs of whole blocks of four beams that all meet one boundary wall first: beams
  // [first, end) meet `wall`, in order of first (laser.cpp).
  struct WallRuns {
    int count = 0;
    int first[8], end[8], wall[8];
  };
  WallRuns wall_runs(const LaserScene& scene, Vec2 origin, double c, double s) const;
  // Per-scan workspace of the static circles (laser.cpp, scan), in the scan's circle order:
  // sensor-frame centre, power d^2 - r^2, radius plus a rounding margin, obstacle id and up to
  // two beam ranges each.
  struct CircleWork {
    std::vector<double> x, y, cc, radius, reach;
    std::vector<int> id, job_slot, job_first, job_end;
    void resize(std::size_t m);
  };
  mutable CircleWork circles_;
  mutable std::vector<float> gauss_;   // per-step noise workspace
  mutable std::vector<double> drop_u_;
};

// The laser's noise draws of one step: for beams 2j and 2j + 1 one Philox4x32-10 block keyed
// by seed, counter (step, j, "LSR2"); gauss[2j], gauss[2j + 1] = both outputs of Box-Muller
// (float math, about 1e-7) from its words 0 and 1, keep_u[2j], keep_u[2j + 1] = its words 2
// and 3 as uniforms in (0, 1) for dropout. gauss and keep_u hold 2 ceil(beams / 2) values.
void laser_noise_draws(std::uint64_t seed, std::uint64_t step, int beams, float* gauss, double* keep_u);

// The scan's beam kernels: "avx2" (four lanes, on x86-64 CPUs that have AVX2) or "baseline"
// (two lanes); both give the same bits. Tests and benchmarks may force the baseline (process
// wide, for scans that start afterwards).
const char* laser_kernels();
void force_baseline_laser_kernels(bool on);

// Benchmarks (bench_barn.py): CPU seconds per scan of robot.laser over the poses, the best of
// `repeats` passes; time_box2d_scans casts the same beams one by one with World::cast_ray.
double time_scans(const World& world, const RobotConfig& robot, const std::vector<Pose>& poses, int repeats);
double time_box2d_scans(const World& world, const RobotConfig& robot, const std::vector<Pose>& poses, int repeats);

}  // namespace iaofc::sim
