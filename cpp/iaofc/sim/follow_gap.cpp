// Follow-the-Gap Method (Sezer & Gokasan, Robotics and Autonomous Systems 60(9), 2012), on the
// scan of a scan sensor or, without one, on the three readings as a three-beam scan: the nearest
// return's safety bubble is removed, the widest gap of beams reading beyond a threshold is
// found, and its centre angle is blended with the goal's bearing by FGM's rule
//   phi = (alpha / d_min * phi_gap + beta * phi_goal) / (alpha / d_min + beta).
// A registry kind (controller_registry.cpp); the rules and options are docs/sim.md's
// "Follow the Gap".
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "iaofc/core/pi.hpp"
#include "iaofc/sim/controller_registry.hpp"
#include "iaofc/sim/laser.hpp"

namespace iaofc::sim {
namespace {

struct FollowGapParams {
  double margin = NAN;         // bubble radius = robot radius + margin (NaN: 0.5 radius)
  double gap_threshold = NAN;  // a beam is free if it reads farther, from the sensor (NaN: 4 radius)
  double alpha = NAN;          // FGM's alpha, a length (NaN: 6 radius)
  double beta = 1.0;           // FGM's beta, the goal's weight
  double heading_gain = 2.0;   // omega = heading_gain * phi (rad/s per rad)
  double slow_distance = NAN;  // front clearance below which v slows (NaN: 4 radius)
  double min_fraction = 0.2;   // least share of the slowed speed
};

// One beam's geometry about the sensor: its direction and how far the robot's rim is along it.
struct Beam {
  double angle, ux, uy, rim;
};

class FollowGap final : public Controller {
 public:
  explicit FollowGap(const FollowGapParams& p) : p_(p), e_(p) {}

  void reset(const EpisodeContext& ctx) override {
    robot_ = ctx.robot;
    const double r = robot_.radius;
    e_ = p_;
    if (std::isnan(p_.margin)) e_.margin = 0.5 * r;
    if (std::isnan(p_.gap_threshold)) e_.gap_threshold = 4.0 * r;
    if (std::isnan(p_.alpha)) e_.alpha = 6.0 * r;
    if (std::isnan(p_.slow_distance)) e_.slow_distance = 4.0 * r;
    front_ = robot_.ray_angle_deg * core::kPi / 180.0;
    // The three readings as beams from the centre, in increasing angle (right, front, left).
    const double side[kNumRays] = {-front_, 0.0, front_};
    for (int k = 0; k < kNumRays; ++k) rays_[k] = Beam{side[k], std::cos(side[k]), std::sin(side[k]), r};
    // The scan's beams, from the scan sensor's own geometry (laser.hpp).
    scan_.clear();
    // Only the laser's: another scan sensor's beams have other angles (a scan carries none).
    const bool laser = robot_.sensor.empty() || robot_.sensor == "laser";
    if (laser && ctx.scan_beams > 0 && robot_.laser.beams == ctx.scan_beams) {
      const LaserScanner scanner(robot_);
      scan_.reserve(static_cast<std::size_t>(ctx.scan_beams));
      for (int k = 0; k < ctx.scan_beams; ++k) {
        const double a = scanner.beam_angle(k);
        scan_.push_back(Beam{a, std::cos(a), std::sin(a), scanner.rim(k)});
      }
    }
    const std::size_t n = std::max<std::size_t>(scan_.size(), kNumRays);
    range_.assign(n, 0.0);
    hit_.assign(n, 0);
    free_.assign(n, 0.0);
  }

  Command command(const Observation& obs) override {
    const FollowGapParams& p = e_;
    // The beams of this step: the scan if it is the one reset prepared for, else the three readings.
    const bool scan = obs.scan && !scan_.empty() && obs.scan->range.size() == scan_.size();
    const Beam* beam = scan ? scan_.data() : rays_;
    const std::size_t n = scan ? scan_.size() : kNumRays;
    for (std::size_t k = 0; k < n; ++k) {
      if (scan) {
        range_[k] = obs.scan->range[k];
        hit_[k] = obs.scan->obstacle[k] != kNoObstacle;
      } else {
        const int i = k == 0 ? kRayRight : k == 1 ? kRayFront : kRayLeft;
        range_[k] = robot_.radius + obs.rays.range[i] * robot_.ray_range;
        hit_[k] = obs.rays.obstacle[i] != kNoObstacle;
      }
    }
    // 1. The nearest return (the first of equals).
    std::size_t nearest = n;
    for (std::size_t k = 0; k < n; ++k)
      if (hit_[k] && (nearest == n || range_[k] < range_[nearest])) nearest = k;
    // 2. The bubble: beams whose ray passes within radius + margin of that point, ahead of the sensor.
    const double bubble = robot_.radius + p.margin;
    for (std::size_t k = 0; k < n; ++k) free_[k] = range_[k];
    double d_min = std::numeric_limits<double>::infinity();
    if (nearest < n) {
      d_min = range_[nearest];
      const double px = d_min * beam[nearest].ux, py = d_min * beam[nearest].uy;
      for (std::size_t k = 0; k < n; ++k) {
        const double along = beam[k].ux * px + beam[k].uy * py;
        const double across = std::abs(beam[k].ux * py - beam[k].uy * px);
        if (along > 0 && across <= bubble) free_[k] = 0.0;
      }
    }
    const double phi_goal =
        wrap_angle(std::atan2(obs.goal.y - obs.pose.y, obs.goal.x - obs.pose.x) - obs.pose.theta);
    // 3. The widest run of free beams (equal widths: the centre nearest the goal's bearing, then the first).
    std::size_t best_lo = n, best_hi = n;
    double best_off = 0.0;
    for (std::size_t k = 0; k < n;) {
      if (!(free_[k] > p.gap_threshold)) {
        ++k;
        continue;
      }
      std::size_t j = k;
      while (j + 1 < n && free_[j + 1] > p.gap_threshold) ++j;
      const double off = std::abs(0.5 * (beam[k].angle + beam[j].angle) - phi_goal);
      const std::size_t width = j - k, best = best_lo == n ? 0 : best_hi - best_lo;
      if (best_lo == n || width > best || (width == best && off < best_off)) {
        best_lo = k;
        best_hi = j;
        best_off = off;
      }
      k = j + 1;
    }
    // 4. Its centre angle; without a gap, the beam reading farthest after the bubble (the first of equals).
    double phi_gap;
    if (best_lo < n) {
      phi_gap = 0.5 * (beam[best_lo].angle + beam[best_hi].angle);
    } else {
      std::size_t far = 0;
      for (std::size_t k = 1; k < n; ++k)
        if (free_[k] > free_[far]) far = k;
      phi_gap = beam[far].angle;
    }
    // 5. FGM's blend; with no return (d_min infinite) the goal's bearing alone.
    double phi = phi_goal;
    if (nearest < n) {
      const double w = p.alpha / std::max(d_min, 1e-9), den = w + p.beta;
      phi = den > 0 ? (w * phi_gap + p.beta * phi_goal) / den : phi_gap;  // alpha = beta = 0: the gap
    }
    // 6. v from the front clearance (beams within the robot's ray angle of the heading).
    double front = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < n; ++k)
      if (std::abs(beam[k].angle) <= front_ + 1e-12) front = std::min(front, range_[k] - beam[k].rim);
    if (!(front < std::numeric_limits<double>::infinity()))
      for (std::size_t k = 0; k < n; ++k) front = std::min(front, range_[k] - beam[k].rim);
    Command c;
    c.omega = p.heading_gain * phi;  // the loop clamps it to omega_max
    c.v = robot_.v_max * std::clamp(front / p.slow_distance, p.min_fraction, 1.0) * std::max(0.0, std::cos(phi));
    return c;
  }

  std::unique_ptr<Controller> clone() const override { return std::make_unique<FollowGap>(*this); }
  std::string name() const override { return "follow_gap"; }

 private:
  FollowGapParams p_, e_;
  RobotConfig robot_;
  double front_ = 0.0;
  Beam rays_[kNumRays] = {};
  std::vector<Beam> scan_;
  std::vector<double> range_, free_;  // per beam (reserved in reset)
  std::vector<char> hit_;
};

}  // namespace

ControllerKind follow_gap_kind() {
  const double inf = std::numeric_limits<double>::infinity();
  ControllerKind k;
  k.name = "follow_gap";
  k.description = "the Follow-the-Gap Method (Sezer & Gokasan 2012) on the scan or the three readings";
  k.options = {
      {"margin", NAN, "bubble radius beyond the robot's (NaN: 0.5 radius)", {}, 0.0, inf},
      {"gap_threshold", NAN, "a beam reading farther than this from the sensor is free (NaN: 4 radius)", {}, 0.0, inf},
      {"alpha", NAN, "FGM's alpha: the gap's weight is alpha / d_min (a length; NaN: 6 radius)", {}, 0.0, inf},
      {"beta", 1.0, "FGM's beta: the goal's weight", {}, 0.0, inf},
      {"heading_gain", 2.0, "omega = heading_gain * phi (rad/s per rad)", {}, 0.0, inf},
      {"slow_distance", NAN, "front clearance below which v slows (NaN: 4 radius)", {}, 1e-9, inf},
      {"min_fraction", 0.2, "least share of v_max the clearance leaves", {}, 0.0, 1.0},
  };
  k.make = [](const core::OptionReader& o) {
    FollowGapParams p;
    p.margin = o.number("margin");
    p.gap_threshold = o.number("gap_threshold");
    p.alpha = o.number("alpha");
    p.beta = o.number("beta");
    p.heading_gain = o.number("heading_gain");
    p.slow_distance = o.number("slow_distance");
    p.min_fraction = o.number("min_fraction");
    return std::unique_ptr<Controller>(std::make_unique<FollowGap>(p));
  };
  return k;
}

}  // namespace iaofc::sim
