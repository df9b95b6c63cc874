// DWA and its nearest-point queries against straightforward references: every point scanned
// for every rollout pose, integrate_unicycle for every pose. Both must give the same bits.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "iaofc/core/pi.hpp"
#include "iaofc/sim/dwa.hpp"
#include "iaofc/sim/nearest_points.hpp"
#include "iaofc/sim/obstacle_memory.hpp"

using namespace iaofc::sim;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

double brute_d2(const std::vector<Vec2>& pts, double x, double y) {
  double m = kInf;
  for (const Vec2& p : pts) {
    const double dx = p.x - x, dy = p.y - y;
    const double d = dx * dx + dy * dy;
    if (d < m) m = d;
  }
  return m;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Points in a few clusters (cylinders' faces, walls) around (cx, cy).
std::vector<Vec2> cluster_points(std::mt19937_64& rng, int n, double cx, double cy, double spread) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec2> pts;
  const int clusters = 1 + static_cast<int>(rng() % 6);
  std::vector<Vec2> centres;
  for (int c = 0; c < clusters; ++c) centres.push_back({cx + spread * u(rng), cy + spread * u(rng)});
  for (int i = 0; i < n; ++i) {
    const Vec2 c = centres[static_cast<std::size_t>(i % clusters)];
    pts.push_back({c.x + 0.2 * spread * u(rng), c.y + 0.2 * spread * u(rng)});
  }
  return pts;
}

// The DWA command as first written: integrate_unicycle for every pose, every point scanned.
Command reference_command(const DWAParams& p, const RobotConfig& robot, const Observation& obs,
                          const ObstacleMemory* memory) {
  const double dt = robot.dt;
  const double v_lo = std::max(0.0, obs.v - p.v_accel * dt), v_hi = std::min(robot.v_max, obs.v + p.v_accel * dt);
  const double w_lo = std::max(-robot.omega_max, obs.omega - p.omega_accel * dt);
  const double w_hi = std::min(robot.omega_max, obs.omega + p.omega_accel * dt);
  const double n_want = std::ceil(p.horizon / dt);
  const int n_roll = static_cast<int>(std::clamp(n_want, 1.0, 1000.0));
  const double roll_dt = n_want > 1000.0 ? p.horizon / 1000.0 : dt;
  const double reach = v_hi * p.horizon + robot.radius + p.clearance_cap;
  std::vector<Vec2> near;
  const Vec2 here{obs.pose.x, obs.pose.y};
  if (obs.scan) {
    const double gap2 = 0.0625 * robot.radius * robot.radius;
    for (const Vec2& pnt : obs.scan->points) {
      if (norm(pnt - here) > reach) continue;
      if (!near.empty()) {
        const double dx = pnt.x - near.back().x, dy = pnt.y - near.back().y;
        if (dx * dx + dy * dy < gap2) continue;
      }
      near.push_back(pnt);
    }
  } else {
    for (std::size_t m = 0; m < memory->size(); ++m)
      if (norm((*memory)[m] - here) <= reach) near.push_back((*memory)[m]);
  }
  const double v_move = 0.05 * robot.v_max;
  double best = -kInf;
  Command out;
  for (int i = 0; i < p.v_samples; ++i) {
    const double v = v_lo + (v_hi - v_lo) * i / (p.v_samples - 1);
    if (v < v_move && v_hi >= v_move) continue;
    for (int j = 0; j < p.omega_samples; ++j) {
      const double w = w_lo + (w_hi - w_lo) * j / (p.omega_samples - 1);
      double clear = p.clearance_cap, free_run = kInf;
      Pose q = obs.pose;
      for (int k = 1; k <= n_roll; ++k) {
        q = integrate_unicycle(obs.pose, v, w, k * roll_dt);
        const double c = std::min(p.clearance_cap, std::sqrt(brute_d2(near, q.x, q.y)) - robot.radius);
        clear = std::min(clear, c);
        if (c < p.safety_margin && !std::isfinite(free_run)) free_run = v * (k - 1) * roll_dt;
      }
      if (std::isfinite(free_run) && v > std::sqrt(2.0 * p.v_accel * free_run)) continue;
      if (std::isfinite(free_run) && free_run <= 0.0) continue;
      const double to_goal = std::atan2(obs.goal.y - q.y, obs.goal.x - q.x);
      const double heading = 1.0 - std::abs(wrap_angle(to_goal - q.theta)) / iaofc::core::kPi;
      const double score = p.heading_weight * heading + p.clearance_weight * std::max(0.0, clear) / p.clearance_cap +
                           p.velocity_weight * v / robot.v_max;
      if (score > best) {
        best = score;
        out.v = v;
        out.omega = w;
      }
    }
  }
  if (!std::isfinite(best)) {
    out.v = 0.0;
    out.omega = obs.dleft() >= obs.dright() ? robot.omega_max : -robot.omega_max;
  }
  return out;
}

RobotConfig jackal_like() {
  RobotConfig r;
  r.radius = 0.267;
  r.v_max = 1.5;
  r.omega_max = 2.0;
  r.dt = 0.05;
  r.v_accel = 10.0;
  r.omega_accel = 20.0;
  r.laser.beams = 1081;
  return r;
}
}  // namespace

TEST_CASE("nearest_d2: both kernels give a plain loop's bits") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  for (int n : {0, 1, 7, 8, 9, 31, 128, 1081}) {
    std::vector<Vec2> pts = cluster_points(rng, n, u(rng), u(rng), 5.0);
    std::vector<double> xs, ys;
    for (const Vec2& p : pts) {
      xs.push_back(p.x);
      ys.push_back(p.y);
    }
    while (xs.size() % 8 != 0) {
      xs.push_back(kInf);
      ys.push_back(kInf);
    }
    for (int q = 0; q < 200; ++q) {
      const double x = u(rng), y = u(rng);
      const double want = brute_d2(pts, x, y);
      CHECK(same_bits(nearest_d2(xs.data(), ys.data(), xs.size(), x, y), want));
      CHECK(same_bits(nearest_d2_baseline(xs.data(), ys.data(), xs.size(), x, y), want));
    }
  }
}

TEST_CASE("NearestPoints: exact within the cutoff, at least the cutoff beyond, inside and outside its region") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  NearestPoints np;
  np.reserve(2000);
  int exact = 0, beyond = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = static_cast<int>(rng() % 600);
    const double scale = trial % 3 == 0 ? 20.0 : 2.0;  // the paper's robot and the Jackal's
    const Vec2 centre{10 * u(rng), 10 * u(rng)};
    const std::vector<Vec2> pts = cluster_points(rng, n, centre.x, centre.y, scale);
    const double extent = scale * (0.5 + 0.5 * (u(rng) + 1.0));
    const double cell = scale * 0.02 * (1.0 + 5.0 * (u(rng) + 1.0));
    const double cutoff = scale * 0.5 * (u(rng) + 1.2);
    np.reset(pts, centre, extent, cell, cutoff);
    CHECK(np.size() == pts.size());
    for (int q = 0; q < 300; ++q) {
      // Mostly inside the region, some beyond it, some on cell boundaries.
      double x = centre.x + 1.2 * extent * u(rng), y = centre.y + 1.2 * extent * u(rng);
      if (q % 10 == 0) x = centre.x - extent + cell * static_cast<double>(rng() % 8);
      if (q % 15 == 0 && !pts.empty()) {
        x = pts[0].x;
        y = pts[0].y;
      }
      const double want = brute_d2(pts, x, y), got = np.d2(x, y);
      if (want <= cutoff * cutoff) {
        ++exact;
        CHECK(same_bits(got, want));
      } else {
        ++beyond;
        CHECK(got >= cutoff * cutoff);
      }
    }
  }
  CHECK(exact > 1000);
  CHECK(beyond > 1000);
  // No points: every query is inf; a degenerate region: every query scans all points.
  np.reset({}, {0, 0}, 1.0, 0.1, 1.0);
  CHECK(np.d2(0.1, 0.2) == kInf);
  const std::vector<Vec2> two{{1, 1}, {2, 3}};
  np.reset(two, {0, 0}, 0.0, 0.1, 0.5);
  CHECK(same_bits(np.d2(1.5, 1.0), brute_d2(two, 1.5, 1.0)));
  np.reset(two, {0, 0}, 1.0, std::numeric_limits<double>::quiet_NaN(), 0.5);
  CHECK(same_bits(np.d2(1.5, 1.0), brute_d2(two, 1.5, 1.0)));
}

TEST_CASE("NearestPoints: when the lists' room is used up, cells scan every point (no allocation, same bits)") {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::vector<Vec2> pts = cluster_points(rng, 64, 0, 0, 10.0);
  NearestPoints np;
  np.reserve(64);  // room for kListRoom cells of every point: far fewer than the 4096 cells
  np.reset(pts, {0, 0}, 10.0, 0.01, 100.0);  // the cutoff keeps every point in every list
  for (int q = 0; q < 5000; ++q) {
    const double x = 10 * u(rng), y = 10 * u(rng);
    REQUIRE(same_bits(np.d2(x, y), brute_d2(pts, x, y)));
  }
}

TEST_CASE("DWA with the laser: every command equals the reference's, bit for bit") {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int variant = 0; variant < 3; ++variant) {
    RobotConfig robot = variant == 1 ? RobotConfig{} : jackal_like();  // {}: the paper's robot
    if (variant == 1) robot.laser.beams = 360;
    DWAParams params;
    if (variant == 2) {  // a cap below the margin: every pose is unsafe
      params.clearance_cap = 0.1;
      params.safety_margin = 0.3;
    }
    DWA dwa(params);
    EpisodeContext ctx;
    ctx.robot = robot;
    dwa.reset(ctx);
    const DWAParams& eff = dwa.effective_params();
    const double s = robot.radius / 0.267;  // lengths scale with the robot
    int moved = 0;
    for (int trial = 0; trial < 120; ++trial) {
      LaserScan scan;
      Observation obs;
      obs.pose = {s * 4 * u(rng), s * 4 * u(rng), 3.2 * u(rng)};
      obs.goal = {obs.pose.x + s * 6 * u(rng), obs.pose.y + s * 6 * u(rng)};
      obs.v = robot.v_max * 0.5 * (u(rng) + 1.0);
      obs.omega = robot.omega_max * u(rng);
      // Tiny turns: the middle samples' arcs switch between integrate_unicycle's series and its
      // exact formula along the rollout, where r (sin - sin_q) cancels.
      if (trial % 10 == 3) obs.omega = 3e-9 * u(rng);
      if (trial % 10 == 7) obs.omega = 1e-7 * u(rng);
      obs.rays.range[kRayLeft] = 0.5 * (u(rng) + 1.0);
      obs.rays.range[kRayRight] = 0.5 * (u(rng) + 1.0);
      const int n = static_cast<int>(rng() % 400);
      scan.points = cluster_points(rng, n, obs.pose.x, obs.pose.y, s * 2.5);
      // Points on a scan are ordered along it: sort by bearing so the thinning sees neighbours.
      std::sort(scan.points.begin(), scan.points.end(), [&](Vec2 a, Vec2 b) {
        return std::atan2(a.y - obs.pose.y, a.x - obs.pose.x) < std::atan2(b.y - obs.pose.y, b.x - obs.pose.x);
      });
      obs.scan = &scan;
      const Command want = reference_command(eff, robot, obs, nullptr);
      const Command got = dwa.command(obs);
      REQUIRE(same_bits(got.v, want.v));
      REQUIRE(same_bits(got.omega, want.omega));
      moved += got.v > 0 ? 1 : 0;
    }
    if (variant != 2) CHECK(moved > 10);  // the comparison covers chosen moves, not only stops
    if (variant == 2) CHECK(moved == 0);
  }
}

TEST_CASE("DWA with the three rays: commands over an episode-like sequence equal the reference's") {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const RobotConfig robot;  // the paper's robot and its three rays
  DWA dwa;
  EpisodeContext ctx;
  ctx.robot = robot;
  dwa.reset(ctx);
  ObstacleMemory memory(dwa.params().memory_steps);
  Observation obs;
  obs.pose = {100, 100, 0.3};
  obs.goal = {400, 380};
  for (int step = 0; step < 150; ++step) {
    obs.step = step;
    for (int r = 0; r < kNumRays; ++r) {
      obs.rays.range[r] = 0.5 * (u(rng) + 1.0);
      obs.rays.obstacle[r] = obs.rays.range[r] < 0.9 ? 1 : kNoObstacle;
    }
    memory.add(obs, robot);
    const Command want = reference_command(dwa.effective_params(), robot, obs, &memory);
    const Command got = dwa.command(obs);
    REQUIRE(same_bits(got.v, want.v));
    REQUIRE(same_bits(got.omega, want.omega));
    // Drive on with the command, as an episode would.
    obs.pose = integrate_unicycle(obs.pose, got.v, got.omega, robot.dt);
    obs.v = got.v;
    obs.omega = got.omega;
  }
}
