#include "iaofc/sim/episode.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

#include "iaofc/core/counter_stream.hpp"
#include "iaofc/core/number_text.hpp"
#include "iaofc/core/pi.hpp"

namespace iaofc::sim {
using core::number_text;
namespace {
using core::kPi;

void require(bool ok, const std::string& name, double value, const char* what) {
  if (!ok) throw std::invalid_argument(name + ": must be " + what + ", got " + number_text(value));
}

// The paper's Turn variable (docs/sim.md): 0 while the front is clear; when an obstacle is
// close ahead, keep turning the same way while it is the same obstacle, otherwise turn
// towards the goal (tie: towards the side with the larger reading).
double next_turn(const Observation& obs, double prev_turn, int prev_front) {
  if (obs.dfront() >= 0.6) return 0.0;
  const int front = obs.rays.obstacle[kRayFront];
  if (prev_turn != 0.0 && front != kNoObstacle && front == prev_front) return prev_turn;
  if (obs.angle_goal < 0) return -1.0;
  if (obs.angle_goal > 0) return 1.0;
  return obs.dleft() >= obs.dright() ? -1.0 : 1.0;
}
}  // namespace

const char* outcome_name(Outcome o) {
  switch (o) {
    case Outcome::Goal: return "goal";
    case Outcome::Collision: return "collision";
    case Outcome::Timeout: return "timeout";
  }
  return "?";
}

void validate_options(const EpisodeOptions& o) {
  const RobotConfig& r = o.robot;
  require(std::isfinite(r.radius) && r.radius > 0, "radius", r.radius, "> 0");
  require(std::isfinite(r.v_max) && r.v_max > 0, "v_max", r.v_max, "> 0");
  require(std::isfinite(r.omega_max) && r.omega_max > 0, "omega_max", r.omega_max, "> 0");
  require(std::isfinite(r.dt) && r.dt > 0 && r.dt <= 10, "dt", r.dt, "in (0, 10]");
  require(std::isfinite(r.ray_range) && r.ray_range > 0, "ray_range", r.ray_range, "> 0");
  require(std::isfinite(r.ray_angle_deg) && r.ray_angle_deg > 0 && r.ray_angle_deg < 180, "ray_angle_deg",
          r.ray_angle_deg, "in (0, 180)");
  require(std::isfinite(o.noise.sigma) && o.noise.sigma >= 0, "noise_sigma", o.noise.sigma, ">= 0");
  require(o.noise.dropout >= 0 && o.noise.dropout <= 1, "dropout", o.noise.dropout, "in [0, 1]");
  require(std::isnan(o.phase) || (std::isfinite(o.phase) && o.phase >= 0 && o.phase <= 1e9), "phase", o.phase,
          "in [0, 1e9] s (NaN: drawn from the seed)");
  require(r.v_accel > 0, "v_accel", r.v_accel, "> 0 (inf: no limit)");
  require(std::isnan(r.slow_distance) || (std::isfinite(r.slow_distance) && r.slow_distance > 0), "slow_distance",
          r.slow_distance, "> 0");
  require(std::isnan(r.min_fraction) || (r.min_fraction >= 0 && r.min_fraction <= 1), "min_fraction",
          r.min_fraction, "in [0, 1]");
  require(r.omega_accel > 0, "omega_accel", r.omega_accel, "> 0 (inf: no limit)");
  // Names an unknown kind or a bad option of it (the laser's: a LaserScanner is built).
  const int scan_beams = make_sensor(r)->scan_beams();
  const Footprint& f = r.footprint;
  if (!f.is_disc()) {
    require(f.count >= 1 && f.count <= kMaxBodyBoxes, "footprint", f.count, "a count of boxes in [1, 8]");
    for (int k = 0; k < f.count; ++k) {
      const BodyBox& b = f.boxes[static_cast<std::size_t>(k)];
      const std::string name = "footprint.boxes[" + std::to_string(k) + "]";
      require(std::isfinite(b.x) && std::isfinite(b.y), name, std::isfinite(b.x) ? b.y : b.x, "finite");
      require(std::isfinite(b.half_x) && b.half_x > 0, name + ".half_x", b.half_x, "> 0");
      require(std::isfinite(b.half_y) && b.half_y > 0, name + ".half_y", b.half_y, "> 0");
    }
    require(f.circumradius() < 1e6, "footprint", f.circumradius(), "within 1e6 of the centre");
  }
  const DriveModel& d = r.drive;
  require(std::isfinite(d.tau_v) && d.tau_v >= 0, "tau_v", d.tau_v, ">= 0");
  require(std::isfinite(d.tau_omega) && d.tau_omega >= 0, "tau_omega", d.tau_omega, ">= 0");
  require(d.latency >= 0 && d.latency <= kMaxLatency, "latency", d.latency, "in [0, 16] control periods");
  require(std::isfinite(d.slip) && d.slip > 0, "slip", d.slip, "> 0");
  require(std::isfinite(d.icr_offset) && std::abs(d.icr_offset) <= 1e6, "icr_offset", d.icr_offset,
          "finite, within 1e6 of the centre");
  require(std::isfinite(d.drift_sigma) && d.drift_sigma >= 0 && d.drift_sigma <= 1e6, "drift_sigma", d.drift_sigma,
          "in [0, 1e6]");
  require(std::isfinite(o.clock_distance) && o.clock_distance >= 0, "clock_distance", o.clock_distance, ">= 0");
  require(std::isfinite(r.sensor_hz) && r.sensor_hz >= 0 && r.sensor_hz <= 1e6, "sensor_hz", r.sensor_hz,
          "in [0, 1e6] (0: a reading every control step)");
  const GuidanceOptions& g = o.guidance;
  require(std::isnan(g.lookahead) || (std::isfinite(g.lookahead) && g.lookahead > 0), "lookahead", g.lookahead, "> 0");
  require(std::isnan(g.margin) || (std::isfinite(g.margin) && g.margin >= 0), "path_margin", g.margin, ">= 0");
  require(std::isnan(g.resolution) || (std::isfinite(g.resolution) && g.resolution > 0), "path_resolution",
          g.resolution, "> 0");
  require(std::isfinite(g.inflation) && g.inflation >= 0, "path_inflation", g.inflation, ">= 0");
  require(std::isnan(g.inflation_weight) || (std::isfinite(g.inflation_weight) && g.inflation_weight >= 0),
          "path_inflation_weight", g.inflation_weight, ">= 0");
  for (const auto& [name, v] : {std::pair<const char*, double>{"obstacle_range", g.obstacle_range},
                                {"raytrace_range", g.raytrace_range}, {"inflation_radius", g.inflation_radius}})
    require(std::isnan(v) || (std::isfinite(v) && v > 0), name, v, "> 0");
  require(std::isnan(g.inscribed_radius) || (std::isfinite(g.inscribed_radius) && g.inscribed_radius >= 0),
          "inscribed_radius", g.inscribed_radius, ">= 0");
  require(std::isnan(g.cost_scaling_factor) || (std::isfinite(g.cost_scaling_factor) && g.cost_scaling_factor >= 0),
          "cost_scaling_factor", g.cost_scaling_factor, ">= 0");
  require(std::isnan(g.replan_hz) || g.replan_hz > 0, "replan_hz", g.replan_hz, "> 0 (inf: every control step)");
  if (g.mode == GuidanceMode::Costmap && scan_beams == 0)
    throw std::invalid_argument(std::string("guidance: 'costmap' is built from a scan: it needs sensor='laser' or "
                                            "another scan sensor (sensor '") + sensor_kind(r) + "' writes none)");
  require(std::isfinite(o.goal_tolerance) && o.goal_tolerance > 0, "goal_tolerance", o.goal_tolerance, "> 0");
  require(o.max_steps >= 1 && o.max_steps <= 100000000, "max_steps", o.max_steps, "in [1, 1e8]");
  require(std::isfinite(o.substep_fraction) && o.substep_fraction > 0 && o.substep_fraction <= 1,
          "substep_fraction", o.substep_fraction, "in (0, 1]");
}

GuidanceOptions effective_guidance(const EpisodeOptions& o) {
  GuidanceOptions g = o.guidance;
  const double r = o.robot.radius;
  if (std::isnan(g.lookahead)) g.lookahead = 6.0 * r;
  if (std::isnan(g.margin)) g.margin = 0.25 * r;
  if (std::isnan(g.resolution)) g.resolution = 0.25 * (r + g.margin);
  if (std::isnan(g.inflation_weight)) g.inflation_weight = kDefaultInflationWeight;
  // The costmap's: move_base's values for the Jackal, scaled by the radius.
  const double k = r / kCostmapReferenceRadius;
  if (std::isnan(g.obstacle_range)) g.obstacle_range = 2.5 * k;
  if (std::isnan(g.raytrace_range)) g.raytrace_range = 3.0 * k;
  if (std::isnan(g.inscribed_radius)) g.inscribed_radius = r;
  if (std::isnan(g.inflation_radius)) g.inflation_radius = 0.30 * k;
  if (std::isnan(g.cost_scaling_factor)) g.cost_scaling_factor = 10.0;
  if (std::isnan(g.replan_hz)) g.replan_hz = kDefaultReplanHz;
  return g;
}

double episode_phase(const EpisodeOptions& o, const Map& map) {
  if (!std::isnan(o.phase)) return o.phase;
  bool periodic = false;
  for (const DynamicObstacle& d : map.dynamic) periodic = periodic || d.mode == MotionMode::Keyframes;
  if (!periodic) return 0.0;
  // One block of the seed's stream under its own purpose word; 53 bits of two words.
  core::Philox32Stream u(core::seed_key(o.seed), {{0, 0, 0, 0x50484153u /* "PHAS" */}}, 0);
  const std::uint64_t hi = u.bits(), lo = u.bits();
  return static_cast<double>(((hi << 32) | lo) >> 11) * 0x1.0p-53 * kPhaseRange;
}

double substeps_per_step(const EpisodeOptions& o, const Map& map) {
  double fastest = 0.0;
  for (const DynamicObstacle& d : map.dynamic)
    fastest = std::max(fastest, Motion(d).max_speed());
  // As in World::sweep_collides.
  const double step_len = std::max(1e-6, o.substep_fraction * o.robot.radius);
  // The centre's speed: v_max, plus the sideways drift of an ICR offset (drift_sigma's noise is unbounded).
  const double v = o.robot.v_max + std::abs(o.robot.drive.icr_offset) * o.robot.omega_max;
  if (!o.robot.footprint.is_disc())  // any body point: |v| + |omega| * circumradius
    return std::ceil((v + o.robot.omega_max * o.robot.footprint.circumradius() + fastest) * o.robot.dt / step_len);
  return std::ceil((v + fastest) * o.robot.dt / step_len);
}

void validate_options(const EpisodeOptions& o, const Map& map) {
  validate_options(o);
  // An episode that starts at its goal has no reference distance: its cost would be inf.
  const double d0 = norm(map.goal - map.start);
  if (!(d0 > o.goal_tolerance))
    throw std::invalid_argument("goal_tolerance: the start of map '" + map.name + "' is within goal_tolerance (" +
                                number_text(o.goal_tolerance) + ") of its goal (distance " + number_text(d0) +
                                "): move the start or the goal, or lower goal_tolerance");
  const double n = substeps_per_step(o, map);
  if (!(n <= kMaxSubsteps))
    throw std::invalid_argument(
        "radius, substep_fraction, v_max, dt, icr_offset: the collision sweep would need " + number_text(n) +
        " sub-steps per control step ((v_max + |icr_offset| omega_max + fastest moving obstacle speed) * dt / (substep_fraction * "
        "radius)), at most " + number_text(kMaxSubsteps) + ": use a larger radius or substep_fraction, or a smaller "
        "v_max or dt");
}

void Trace::clear() {
  for (auto* p : {&x, &y, &theta, &time, &v, &omega, &steer, &distance_front, &distance_front_left,
                  &distance_front_right, &angle_goal, &turn, &distance_goal, &clearance, &dynamic_x,
                  &dynamic_y, &dynamic_angle, &scan, &lookahead_x, &lookahead_y})
    p->clear();
  num_dynamic = 0;
  scan_beams = 0;
}

void Trace::reserve(std::size_t steps, std::size_t nd) {
  for (auto* p : {&x, &y, &theta, &time}) p->reserve(steps + 1);
  for (auto* p : {&v, &omega, &steer, &distance_front, &distance_front_left, &distance_front_right,
                  &angle_goal, &turn, &distance_goal, &clearance})
    p->reserve(steps);
  for (auto* p : {&dynamic_x, &dynamic_y, &dynamic_angle}) p->reserve((steps + 1) * nd);
}

double episode_cost(const EpisodeResult& r, const Map& map, const RobotConfig& robot) {
  const double s_ref = norm(map.goal - map.start);
  const double t_ref = s_ref / robot.v_max;
  if (r.outcome == Outcome::Goal) return r.time / t_ref + r.path_length / s_ref;
  return 10.0 + 10.0 * r.final_distance / s_ref;
}

double episode_cost(const EpisodeResult& r, const Map& map, const RobotConfig& robot, CostMode mode) {
  if (mode == CostMode::Paper) return episode_cost(r, map, robot);
  const double s_ref = norm(map.goal - map.start);
  if (r.outcome == Outcome::Goal) {
    const double ot = std::isnan(map.optimal_time) ? s_ref / robot.v_max : map.optimal_time;
    const double metric = ot / std::clamp(r.time, 2.0 * ot, 8.0 * ot);
    return 1.0 - 2.0 * metric;
  }
  return 1.0 + std::min(1.0, r.final_distance / s_ref);
}

void EpisodeStepper::record_pose(double t) {
  if (!trace_) return;
  trace_->x.push_back(q_.x);
  trace_->y.push_back(q_.y);
  trace_->theta.push_back(q_.theta);
  trace_->time.push_back(t);
  const std::size_t nd = world_->num_dynamic();
  for (std::size_t j = 0; j < nd; ++j) {
    const Pose d = world_->dynamic_pose(j);
    trace_->dynamic_x.push_back(d.x);
    trace_->dynamic_y.push_back(d.y);
    trace_->dynamic_angle.push_back(d.theta);
  }
}

void EpisodeStepper::reset(World& world, const EpisodeOptions& o, Trace* trace) {
  const Map& map = world.map();
  validate_options(o, map);
  world_ = &world;
  map_ = &map;
  o_ = o;
  trace_ = trace;
  world.set_time_offset(episode_phase(o, map));
  world.reset();
  q_ = Pose{map.start.x, map.start.y, map.start_heading()};
  goal_distance_ = norm(map.goal - Vec2{q_.x, q_.y});
  ctx_ = EpisodeContext{};
  ctx_.map = &map;
  ctx_.robot = o.robot;
  ctx_.start = map.start;
  ctx_.goal = map.goal;
  ctx_.start_heading = q_.theta;
  // The sensor: made again only when its kind changes, reconfigured for every episode.
  if (!sensor_ || std::strcmp(sensor_->kind(), sensor_kind(o.robot)) != 0) sensor_ = make_sensor(o.robot);
  else sensor_->configure(o.robot);
  ctx_.scan_beams = sensor_->scan_beams();
  shield_.configure(o.robot, ctx_.scan_beams);

  const std::size_t nd = world.num_dynamic();
  if (trace) {
    trace->clear();
    // Reserved up front so that recording does not allocate per step (capped: very long
    // timeouts grow the vectors past the cap instead of reserving gigabytes).
    trace->reserve(static_cast<std::size_t>(std::min(o.max_steps, 20000)), nd);
    trace->num_dynamic = nd;
    if (o.trace_scan && sensor_->scan_beams() > 0) {
      trace->scan_beams = static_cast<std::size_t>(sensor_->scan_beams());
      trace->scan.reserve(static_cast<std::size_t>(std::min(o.max_steps, 2000)) * trace->scan_beams);
    }
  }
  path_ = nullptr;
  use_sensed_ = o.guidance.mode == GuidanceMode::Costmap;
  if (use_sensed_) {
    const GuidanceOptions g = effective_guidance(o);
    sensed_.reset(map.width, map.height, map.goal, g, o.robot.dt, o.profile);
  }
  if (o.guidance.mode == GuidanceMode::Path) {
    const GuidanceOptions g = effective_guidance(o);
    path_ = &world.guidance_path(o.robot.radius + g.margin, g.resolution, g.inflation, g.inflation_weight);
    follower_.reset(path_);
    lookahead_ = g.lookahead;
  }
  if (path_ || use_sensed_) {
    if (trace) {
      trace->lookahead_x.reserve(static_cast<std::size_t>(std::min(o.max_steps, 20000)));
      trace->lookahead_y.reserve(static_cast<std::size_t>(std::min(o.max_steps, 20000)));
    }
  }
  res_ = EpisodeResult{};
  res_.phase = world.time_offset();
  d0_ = norm(map.goal - map.start);
  prev_turn_ = prev_v_ = prev_omega_ = 0.0;
  prev_front_ = kNoObstacle;
  for (Command& c : pending_) c = Command{0.0, 0.0};
  pending_head_ = 0;
  exec_v_ = exec_omega_ = 0.0;
  // First-order lag over a period of constant input u from x0: x(dt) = x0 + (u - x0) a, with
  // a = 1 - exp(-dt / tau), and the period's mean x0 + (u - x0) m, with m = 1 - (tau / dt) a.
  const DriveModel& dm = o.robot.drive;
  lag_v_ = dm.tau_v > 0 ? -std::expm1(-o.robot.dt / dm.tau_v) : 1.0;
  lag_omega_ = dm.tau_omega > 0 ? -std::expm1(-o.robot.dt / dm.tau_omega) : 1.0;
  mean_v_ = dm.tau_v > 0 ? 1.0 - dm.tau_v / o.robot.dt * lag_v_ : 1.0;
  mean_omega_ = dm.tau_omega > 0 ? 1.0 - dm.tau_omega / o.robot.dt * lag_omega_ : 1.0;
  clock_step_ = o.clock_distance > 0 ? -1 : 0;
  last_tick_ = -1;
  last_scan_ = nullptr;
  clearance_hint_ = ClearanceHint{};
  trig_ = HeadingTrig{};
  min_clear_ = std::numeric_limits<double>::infinity();
  sum_clear_ = sum_heading_ = sum_domega_ = 0.0;
  step_ = 0;
  done_ = observed_ = finished_ = false;
  t_start_ = std::chrono::steady_clock::now();
  if (world.body_collides(q_, o.robot)) {
    res_.outcome = Outcome::Collision;
    done_ = true;
  }
  if (done_ || step_ >= o_.max_steps) finish();
}

const Observation& EpisodeStepper::observe() {
  // Also once after the end (the final state's observation, for an external driver).
  if (observed_ || !world_) return obs_;
  const Map& map = *map_;
  const RobotConfig& robot = o_.robot;
  const double t = step_ * robot.dt;
  Observation& obs = obs_;
  obs = Observation{};
  obs.step = step_;
  obs.time = t;
  obs.pose = q_;
  obs.goal = map.goal;
  if (path_) obs.goal = follower_.update({q_.x, q_.y}, lookahead_);
  const double t0 = o_.profile ? profile_clock() : 0.0;
  bool fresh = true;  // a new reading this step (with sensor_hz, not the last tick's again)
  SenseStep sense;
  sense.noise = &o_.noise;
  sense.seed = o_.seed;
  sense.step = static_cast<std::uint64_t>(step_);
  sense.ray_range = robot.ray_range;
  sense.trig = &trig_;
  if (robot.sensor_hz > 0) {
    // The latest reading at or before t, at tick k = floor(t * sensor_hz); a new one lies in
    // (t - dt, t], on the last period's arc (the noise keyed by the tick).
    const long long tick = static_cast<long long>(std::floor(t * robot.sensor_hz + 1e-9));
    if (tick == last_tick_) {
      obs.rays = last_rays_;
      obs.scan = last_scan_;
      fresh = false;
    } else {
      sense.step = static_cast<std::uint64_t>(tick);
      const double ts = static_cast<double>(tick) / robot.sensor_hz;
      const double into = ts - (t - robot.dt);
      if (step_ == 0 || !(into < robot.dt)) {
        sensor_->sense(*world_, q_, sense, obs);
      } else {
        const Pose qs = integrate_planar(period_q_, period_v_, period_vy_, period_w_, std::max(0.0, into));
        HeadingTrig trig;
        sense.trig = &trig;
        const double now = world_->time();
        world_->set_time(std::max(0.0, ts));
        sensor_->sense(*world_, qs, sense, obs);
        world_->set_time(now);
      }
      last_tick_ = tick;
      last_rays_ = obs.rays;
      last_scan_ = obs.scan;
    }
  } else {
    sensor_->sense(*world_, q_, sense, obs);
  }
  if (o_.profile) res_.profile.scan += profile_clock() - t0;
  // The sensed costmap's guidance: the scan updates the map, the planner the look-ahead point.
  // A reading already marked (sensor_hz's last tick again) adds nothing: no points this step.
  if (use_sensed_) {
    const LaserScan* scan = fresh ? obs.scan : nullptr;
    obs.goal = scan ? sensed_.update(scan->origin, scan->points.data(), scan->points.size(), {q_.x, q_.y}, step_)
                    : sensed_.update({q_.x, q_.y}, nullptr, 0, {q_.x, q_.y}, step_);
  }
  const Vec2 to_goal = obs.goal - Vec2{q_.x, q_.y};
  obs.angle_goal = -wrap_angle(std::atan2(to_goal.y, to_goal.x) - q_.theta) / kPi;
  // With a path: the share of the path still ahead of the robot's progress.
  // Without a path obs.goal is the goal, so norm(to_goal) is goal_distance_.
  obs.distance_goal = path_        ? follower_.remaining_fraction()
                      : use_sensed_ ? sensed_.remaining_fraction()
                      : d0_ > 0 ? std::min(1.0, goal_distance_ / d0_) : 0.0;
  obs.v = prev_v_;
  obs.omega = prev_omega_;
  obs.turn = next_turn(obs, prev_turn_, prev_front_);
  observed_ = true;
  return obs;
}

bool EpisodeStepper::step(const Command& cmd) {
  if (done_) return true;
  const Map& map = *map_;
  const RobotConfig& robot = o_.robot;
  World& world = *world_;
  const double t = step_ * robot.dt;
  record_pose(t);
  const Observation& obs = observe();
  const DriveModel& drive = robot.drive;
  const double v_lo = drive.reverse ? -robot.v_max : 0.0;
  double v = std::isfinite(cmd.v) ? std::clamp(cmd.v, v_lo, robot.v_max) : 0.0;
  double w = std::isfinite(cmd.omega) ? std::clamp(cmd.omega, -robot.omega_max, robot.omega_max) : 0.0;
  // Acceleration limits: the command moves at most accel * dt from the previous one (the
  // robot starts at rest). Infinite (the default) leaves the command as it is.
  if (std::isfinite(robot.v_accel)) {
    const double dv = robot.v_accel * robot.dt;
    v = std::clamp(v, std::max(v_lo, prev_v_ - dv), std::min(robot.v_max, prev_v_ + dv));
  }
  if (std::isfinite(robot.omega_accel)) {
    const double dw = robot.omega_accel * robot.dt;
    w = std::clamp(w, std::max(-robot.omega_max, prev_omega_ - dw), std::min(robot.omega_max, prev_omega_ + dw));
  }
  if (shield_.enabled()) {
    const double ts = o_.profile ? profile_clock() : 0.0;
    if (shield_.filter(obs, prev_v_, prev_omega_, v, w)) ++res_.shield_steps;
    if (o_.profile) res_.profile.shield += profile_clock() - ts;
  }
  // What the robot executes this period (DriveModel): the ideal drive, the command itself; else
  // the command of `latency` periods ago, tracked by each axis's lag (the period's mean velocity,
  // held over the period so that the motion stays an arc), its turn divided by the slip.
  double v_run = v, w_run = w;
  if (!drive.ideal()) {
    Command applied{v, w};
    if (drive.latency > 0) {
      std::swap(applied, pending_[pending_head_]);
      pending_head_ = (pending_head_ + 1) % drive.latency;
    }
    v_run = exec_v_ + (applied.v - exec_v_) * mean_v_;
    w_run = (exec_omega_ + (applied.omega - exec_omega_) * mean_omega_) / drive.slip;
    exec_v_ += (applied.v - exec_v_) * lag_v_;
    exec_omega_ += (applied.omega - exec_omega_) * lag_omega_;
  }
  // A skid's drift (DriveModel::icr_offset, drift_sigma): the centre's sideways velocity, and the
  // period's velocity noise, keyed by (seed, step) under its own purpose word (block counter in
  // word 2, so the normal's rejection draws never reach another step's blocks).
  double vy_run = 0.0;
  if (drive.skids()) {
    vy_run = -drive.icr_offset * w_run;
    if (drive.drift_sigma > 0) {
      const auto k = static_cast<std::uint64_t>(step_);
      core::Philox32Stream u(core::seed_key(o_.seed), {{static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(k >> 32),
                                                        0, 0x44524654u /* "DRFT" */}}, 2);
      const double sd = drive.drift_sigma * std::abs(w_run);
      v_run += sd * u.normal();
      vy_run += sd * u.normal();
    }
  }
  // The sweep's pose at the fraction it stopped at is integrate_planar(q_, v_run, vy_run, w_run, frac * dt).
  Pose end;
  const double t0 = o_.profile ? profile_clock() : 0.0;
  const double hit = world.sweep_collides(q_, v_run, w_run, robot, o_.substep_fraction, &end, &trig_, vy_run);
  if (o_.profile) res_.profile.collision += profile_clock() - t0;
  const double frac = hit < 0 ? 1.0 : hit;
  period_q_ = q_;
  period_v_ = v_run;
  period_w_ = w_run;
  period_vy_ = vy_run;
  q_ = end;
  res_.path_length += (vy_run == 0.0 ? std::abs(v_run) : std::hypot(v_run, vy_run)) * frac * robot.dt;
  sum_heading_ += std::abs(w_run) * frac * robot.dt;
  if (step_ > 0) sum_domega_ += std::abs(w - prev_omega_);
  world.set_time(t + frac * robot.dt);

  double clear = std::numeric_limits<double>::quiet_NaN();
  if (o_.clearance) {
    clear = hit >= 0 ? 0.0 : world.clearance({q_.x, q_.y}, robot.radius, &clearance_hint_);
    min_clear_ = std::min(min_clear_, clear);
    sum_clear_ += clear;
  }
  if (trace_) {
    trace_->v.push_back(v);
    trace_->omega.push_back(w);
    trace_->steer.push_back(cmd.steer);
    trace_->distance_front.push_back(obs.dfront());
    trace_->distance_front_left.push_back(obs.dleft());
    trace_->distance_front_right.push_back(obs.dright());
    trace_->angle_goal.push_back(obs.angle_goal);
    trace_->turn.push_back(obs.turn);
    trace_->distance_goal.push_back(obs.distance_goal);
    trace_->clearance.push_back(clear);
    if (path_ || use_sensed_) {
      trace_->lookahead_x.push_back(obs.goal.x);
      trace_->lookahead_y.push_back(obs.goal.y);
    }
    if (trace_->scan_beams) trace_->scan.insert(trace_->scan.end(), obs.scan->range.begin(), obs.scan->range.end());
  }
  prev_turn_ = obs.turn;
  prev_front_ = obs.rays.obstacle[kRayFront];
  prev_v_ = v;
  prev_omega_ = w;
  ++step_;
  observed_ = false;
  goal_distance_ = norm(map.goal - Vec2{q_.x, q_.y});
  if (clock_step_ < 0 && norm(Vec2{q_.x, q_.y} - map.start) >= o_.clock_distance) clock_step_ = step_;
  if (hit >= 0) {
    res_.outcome = Outcome::Collision;
    done_ = true;
  } else if (goal_distance_ <= o_.goal_tolerance) {
    res_.outcome = Outcome::Goal;
    done_ = true;
  }
  // The time limit counts from the clock's start (and bounds the wait for it).
  const int elapsed = clock_step_ >= 0 ? step_ - clock_step_ : step_;
  if (done_ || elapsed >= o_.max_steps) finish();
  return done_;
}

void EpisodeStepper::finish() {
  if (finished_) return;
  finished_ = true;
  const auto t_end = std::chrono::steady_clock::now();
  World& world = *world_;
  const Map& map = *map_;
  const RobotConfig& robot = o_.robot;
  record_pose(world.time());
  const int step = step_;
  res_.steps = step;
  if (!done_) res_.outcome = Outcome::Timeout;
  done_ = true;
  // The clock's time (all of it without clock_distance; 0 if it never started).
  res_.time = (step - (clock_step_ >= 0 ? clock_step_ : step)) * robot.dt;
  res_.final_pose = q_;
  res_.final_distance = goal_distance_;
  res_.heading_smoothness = res_.path_length > 0 ? sum_heading_ / res_.path_length : 0.0;
  res_.omega_smoothness = step > 1 ? sum_domega_ / (step - 1) / robot.dt : 0.0;
  if (o_.clearance) {
    if (step == 0) {  // collided at the start (or no step): the start pose is all there is
      res_.min_clearance = res_.mean_clearance =
          res_.outcome == Outcome::Collision ? 0.0 : world.clearance({q_.x, q_.y}, robot.radius);
    } else {
      res_.min_clearance = min_clear_;
      res_.mean_clearance = sum_clear_ / step;
    }
  } else {
    res_.min_clearance = res_.mean_clearance = std::numeric_limits<double>::quiet_NaN();
  }
  res_.compute_time_per_step =
      step > 0 ? std::chrono::duration<double>(t_end - t_start_).count() / step : 0.0;
  res_.cost = episode_cost(res_, map, robot, o_.cost);
  if (use_sensed_) {
    res_.guidance = sensed_.stats();
    res_.profile.costmap = res_.guidance.costmap_time;
    res_.profile.planning = res_.guidance.planning_time;
  }
}

EpisodeResult run_episode(World& world, Controller& controller, const EpisodeOptions& o, Trace* trace,
                          const std::function<void()>& interrupt_check) {
  EpisodeStepper stepper;
  stepper.reset(world, o, trace);
  controller.reset(stepper.context());
  while (!stepper.done()) {
    // may throw (Ctrl-C); every 8 steps, so that a step as slow as a 100000-beam scan is
    // still seen within a fraction of a second
    if ((stepper.steps() & 7) == 7 && interrupt_check) interrupt_check();
    if (o.profile) {
      const Observation& obs = stepper.observe();
      const double t0 = profile_clock();
      const Command cmd = controller.command(obs);
      stepper.add_control_time(profile_clock() - t0);
      stepper.step(cmd);
    } else {
      stepper.step(controller.command(stepper.observe()));
    }
  }
  return stepper.result();
}

}  // namespace iaofc::sim
