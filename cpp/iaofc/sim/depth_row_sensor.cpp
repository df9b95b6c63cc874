// One row of a stereo depth camera (an Intel RealSense D435 by default) as a planar scan, as
// depthimage_to_laserscan makes one: the image's columns are evenly spaced in the image plane
// (a pinhole, not evenly in angle), each measures the depth z along the optical axis (its
// range is z / cos(angle)), the stereo noise grows with z^2, and pixels nearer than the minimum
// depth or beyond the maximum are invalid: no return. docs/sim.md, "The depth row".
#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "iaofc/core/number_text.hpp"
#include "iaofc/core/pi.hpp"
#include "iaofc/sim/laser.hpp"
#include "iaofc/sim/sensor.hpp"
#include "iaofc/sim/world.hpp"

namespace iaofc::sim {
namespace {
using core::kDeg;

// Defaults: the D435's depth stream (Intel RealSense D400 series datasheet: 87 deg horizontal
// field of view at 848 x 480, baseline 50 mm, range about 0.3 to 10 m) and Intel's typical
// subpixel RMS of 0.08 (the white paper "Tuning depth cameras for best performance"). Lengths in
// map units: these are metres, BARN's unit.
std::vector<core::OptionSpec> depth_row_options() {
  return {
      {"columns", 848.0, "columns of the row (an integer), evenly spaced in the image plane", {}, 1, 100000},
      {"fov_deg", 87.0, "horizontal field of view, degrees", {}, 1, 179},
      {"min_depth", 0.3, "nearest valid depth z; nearer pixels are invalid (the blind zone)", {}, 0, 1e9},
      {"max_depth", 10.0, "farthest valid depth z", {}, 1e-9, 1e9},
      {"offset", 0.0, "the camera's distance ahead of the centre (|offset| < radius)", {}, -1e9, 1e9},
      {"baseline", 0.05, "stereo baseline", {}, 1e-9, 1e9},
      {"subpixel", 0.08, "disparity noise RMS, pixels (0: noiseless)", {}, 0, 100},
      {"image_width", 848.0, "the image's width in pixels, which sets the focal length of the noise", {}, 1, 100000},
      {"sector_deg", 0.0, "width of the three readings' sectors, degrees (0: ray_angle_deg)", {}, 0, 360},
  };
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("sensor 'depth_row': " + what);
}

class DepthRowSensor final : public Sensor {
 public:
  const char* kind() const override { return "depth_row"; }

  void configure(const RobotConfig& robot) override {
    const core::OptionReader o = read_sensor_options(robot);
    const double columns = o.number("columns");
    require(columns == std::floor(columns), "option 'columns' must be an integer, got " + core::number_text(columns));
    min_z_ = o.number("min_depth");
    max_z_ = o.number("max_depth");
    require(min_z_ < max_z_, "option 'min_depth' = " + core::number_text(min_z_) + " must be below 'max_depth' = " +
                                 core::number_text(max_z_));
    offset_ = o.number("offset");
    require(std::abs(offset_) < robot.radius, "option 'offset' = " + core::number_text(offset_) +
                                                  " must be inside the robot (|offset| < radius)");
    n_ = static_cast<int>(columns);
    const double tan_half = std::tan(0.5 * o.number("fov_deg") * kDeg);
    // Stereo depth noise (Intel's formula): sigma_z = z^2 subpixel / (f_px baseline), with the
    // image's focal length in pixels f_px = (image_width / 2) / tan(fov / 2).
    noise_k_ = o.number("subpixel") / (0.5 * o.number("image_width") / tan_half * o.number("baseline"));
    const auto n = static_cast<std::size_t>(n_);
    ux_.resize(n);
    uy_.resize(n);
    cos_.resize(n);
    reach_.resize(n);
    rim_.resize(n);
    angle_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      // Pinhole: column k's centre u = k + 1/2 of n, principal point n / 2, focal length
      // (n / 2) / tan(fov / 2) in the row's pixels; increasing angle (counter-clockwise) as the
      // laser's beams.
      const double a = std::atan(tan_half * (2.0 * static_cast<double>(k) + 1.0 - n_) / n_);
      angle_[k] = a;
      ux_[k] = std::cos(a);
      uy_[k] = std::sin(a);
      cos_[k] = ux_[k];
      reach_[k] = max_z_ / cos_[k];  // the farthest valid depth along this column
      const double b = offset_ * ux_[k];
      rim_[k] = -b + std::sqrt(std::max(0.0, b * b - (offset_ * offset_ - robot.radius * robot.radius)));
    }
    range_max_ = *std::max_element(reach_.begin(), reach_.end());
    // The three readings' sectors: the columns within half a sector of +ray_angle, 0, -ray_angle
    // (so clipped to the field of view), at least the nearest column.
    const double side = robot.ray_angle_deg * kDeg;
    const double sector = o.number("sector_deg");
    const double half = 0.5 * (sector > 0 ? sector : robot.ray_angle_deg) * kDeg;
    const double centres[kNumRays] = {side, 0.0, -side};
    for (int i = 0; i < kNumRays; ++i) {
      int lo = n_, hi = -1, nearest = 0;
      for (int k = 0; k < n_; ++k) {
        const double off = std::abs(angle_[static_cast<std::size_t>(k)] - centres[i]);
        if (off <= half + 1e-12) {
          lo = std::min(lo, k);
          hi = std::max(hi, k);
        }
        if (off < std::abs(angle_[static_cast<std::size_t>(nearest)] - centres[i])) nearest = k;
      }
      if (hi < lo) lo = hi = nearest;
      lo_[i] = lo;
      hi_[i] = hi;
    }
    scan_.range.reserve(n);
    scan_.obstacle.reserve(n);
    scan_.points.reserve(n);
    gauss_.resize(n + 1);  // whole pairs of draws
    keep_.resize(n + 1);
  }

  void sense(const World& world, const Pose& q, const SenseStep& s, Observation& obs) override {
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.theta))
      throw std::invalid_argument("depth_row: pose must be finite");
    const double c = std::cos(q.theta), sn = std::sin(q.theta);
    const Vec2 o{q.x + offset_ * c, q.y + offset_ * sn};
    scan_.origin = o;
    scan_.heading = q.theta;
    const auto n = static_cast<std::size_t>(n_);
    scan_.range.resize(n);
    scan_.obstacle.resize(n);
    // Depth per column (the World's ray casts, the moving obstacles at their current pose).
    for (std::size_t k = 0; k < n; ++k) {
      const double wx = c * ux_[k] - sn * uy_[k], wy = sn * ux_[k] + c * uy_[k];
      const RayHit h = world.cast_ray(o, q.theta + angle_[k], wx, wy, reach_[k]);
      scan_.obstacle[k] = h.obstacle;
      scan_.range[k] = h.distance * cos_[k];  // z, for now
    }
    // Noise: z^2-proportional stereo noise and the episode's dropout, with the laser's draws
    // (keyed by seed, step, column: the same on any thread). The episode's noise_sigma does not
    // apply: the depth's noise is the stereo model's.
    const double dropout = s.noise ? s.noise->dropout : 0.0;
    const bool noisy = noise_k_ > 0.0 || dropout > 0.0;
    if (noisy) laser_noise_draws(s.seed, s.step, n_, gauss_.data(), keep_.data());
    for (std::size_t k = 0; k < n; ++k) {
      if (scan_.obstacle[k] == kNoObstacle) {
        scan_.range[k] = range_max_;
        continue;
      }
      double z = scan_.range[k];
      if (noisy) z += noise_k_ * z * z * static_cast<double>(gauss_[k]);
      const bool valid = z >= min_z_ && z <= max_z_ && !(noisy && keep_[k] < dropout);
      scan_.range[k] = valid ? z / cos_[k] : range_max_;
      scan_.obstacle[k] = valid ? scan_.obstacle[k] : kNoObstacle;
    }
    // The returns' world-frame hit points.
    scan_.points.clear();
    for (std::size_t k = 0; k < n; ++k) {
      if (scan_.obstacle[k] == kNoObstacle) continue;
      const double wx = c * ux_[k] - sn * uy_[k], wy = sn * ux_[k] + c * uy_[k];
      scan_.points.push_back({o.x + scan_.range[k] * wx, o.y + scan_.range[k] * wy});
    }
    // The three readings: per sector the least (range - rim) / ray_range, clipped to [0, 1].
    for (int i = 0; i < kNumRays; ++i) {
      double m = 1.0;
      int who = kNoObstacle;
      for (int k = lo_[i]; k <= hi_[i]; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        if (scan_.obstacle[kk] == kNoObstacle) continue;
        const double v = std::clamp((scan_.range[kk] - rim_[kk]) / s.ray_range, 0.0, 1.0);
        if (v < m || (who == kNoObstacle && v <= m)) {
          m = v;
          who = v < 1.0 ? scan_.obstacle[kk] : kNoObstacle;
        }
      }
      obs.rays.range[i] = m;
      obs.rays.obstacle[i] = who;
    }
    obs.scan = &scan_;
  }

  int scan_beams() const override { return n_; }
  double scan_range() const override { return range_max_; }

 private:
  int n_ = 0;
  double min_z_ = 0.0, max_z_ = 0.0, offset_ = 0.0, noise_k_ = 0.0, range_max_ = 0.0;
  std::vector<double> angle_, ux_, uy_, cos_, reach_, rim_;  // per column (sensor frame)
  int lo_[kNumRays] = {0, 0, 0}, hi_[kNumRays] = {0, 0, 0};
  LaserScan scan_;
  std::vector<float> gauss_;
  std::vector<double> keep_;
};

}  // namespace

SensorKind depth_row_sensor_kind() {
  return {"depth_row", "one row of a stereo depth camera (RealSense D435-like) as a planar scan: pinhole columns, "
                       "depth noise growing with z^2, no return outside [min_depth, max_depth]",
          depth_row_options(), [] { return std::unique_ptr<Sensor>(std::make_unique<DepthRowSensor>()); }};
}

}  // namespace iaofc::sim
