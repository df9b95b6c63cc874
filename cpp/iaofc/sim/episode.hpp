// One navigation episode: the controller loop over a World, its metrics, its cost, and
// on request the full per-step trace.
#pragma once
#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "iaofc/sim/controller.hpp"
#include "iaofc/sim/sensor.hpp"
#include "iaofc/sim/shield.hpp"
#include "iaofc/sim/world.hpp"

namespace iaofc::sim {

enum class Outcome { Goal, Collision, Timeout };
const char* outcome_name(Outcome o);  // "goal", "collision", "timeout"

// What an episode's cost measures (docs/sim.md, Cost): the paper's time + length cost, or
// BARN's navigation metric turned into a cost (docs/barn.md, "The BARN cost").
enum class CostMode { Paper, Barn };

struct EpisodeOptions {
  RobotConfig robot;
  SensorNoise noise;
  double goal_tolerance = 10.0;  // goal reached when the centre is this close
  int max_steps = 2000;          // timeout
  std::uint64_t seed = 0;        // sensor noise stream
  bool clearance = true;         // compute min / mean clearance (a b2Distance query per step)
  bool trace_scan = false;       // with a trace and the laser: record every scan
  GuidanceOptions guidance;      // goal (the paper) or a look-ahead point on a planned path
  bool profile = false;          // time the step's phases (EpisodeResult::profile; not deterministic)
  double substep_fraction = 0.25;  // collision sub-step length / robot radius
  CostMode cost = CostMode::Paper;
  // The episode's clock starts once the robot's centre is this far from its start (the BARN
  // challenge's run.py: 0.1 m); time, the time limit (max_steps) and the cost count from then.
  // 0: from the first step (the paper). Before it starts, max_steps periods also end the episode.
  double clock_distance = 0.0;
  // The world's time (s) at the robot's start: where the moving obstacles are on their paths
  // (Gazebo's animations run from the world's load, not from the robot's start). NaN: drawn
  // from `seed` (episode_phase) for a map with keyframed obstacles, 0 otherwise.
  double phase = std::numeric_limits<double>::quiet_NaN();
};
// Range of the drawn phase: uniform in [0, kPhaseRange) s, an hour, far longer than any
// animation, so that every obstacle's own phase is spread over its whole loop.
constexpr double kPhaseRange = 3600.0;
// The phase an episode with these options starts at on this map: options.phase if given;
// else, for a map with keyframed obstacles, a uniform draw in [0, kPhaseRange) from its own
// sub-stream of options.seed (the sensor noise's draws are unchanged); else 0.
double episode_phase(const EpisodeOptions& o, const Map& map);
// Throws std::invalid_argument naming the first bad option.
void validate_options(const EpisodeOptions& o);
// The guidance options with the robot's derived values filled in (NaN -> lookahead 6 radius,
// path_margin 0.25 radius, path_resolution (radius + margin) / 4).
GuidanceOptions effective_guidance(const EpisodeOptions& o);
// Most collision sub-steps a control step may take: (v_max + the map's fastest moving
// obstacle) * dt / (substep_fraction * radius). More would make one step take seconds.
constexpr double kMaxSubsteps = 1e5;
// validate_options(o), then the options against the map: throws std::invalid_argument naming
// radius, substep_fraction, v_max and dt if a step would need more than kMaxSubsteps sub-steps,
// and goal_tolerance if the map's start is within it of the goal (the cost would be inf).
void validate_options(const EpisodeOptions& o, const Map& map);
// Collision sub-steps of one control step at full speed (what the bound above limits).
double substeps_per_step(const EpisodeOptions& o, const Map& map);

// With EpisodeOptions::profile: CPU seconds of the thread per phase over the episode
// (profile_clock; not deterministic).
struct StepProfile {
  double scan = 0.0;       // the sensor (laser scan, noise, hit points; or the three rays)
  double costmap = 0.0;    // guidance = costmap: marking, clearing, inflation
  double planning = 0.0;   // guidance = costmap: replanning
  double control = 0.0;    // the controller's command (run_episode only)
  double collision = 0.0;  // the swept collision test and the move
  double shield = 0.0;     // the safety shield's check of each command (shield_horizon > 0)
};

struct EpisodeResult {
  Outcome outcome = Outcome::Timeout;
  int steps = 0;
  double time = 0.0;           // steps * dt (with clock_distance: the steps since the clock started)
  double path_length = 0.0;
  double min_clearance = 0.0;  // after each step, 0 at a collision; NaN if options.clearance is off
  double mean_clearance = 0.0;
  double heading_smoothness = 0.0;  // sum |d theta| / path length (rad per unit)
  double omega_smoothness = 0.0;    // mean |d omega| / dt (rad/s^2)
  double compute_time_per_step = 0.0;  // wall-clock seconds (not deterministic)
  double final_distance = 0.0;  // to the goal
  double cost = 0.0;            // episode_cost
  double phase = 0.0;           // the world's time at the start (episode_phase)
  int shield_steps = 0;         // steps whose command the safety shield replaced (shield.hpp)
  Pose final_pose;
  GuidanceStats guidance;       // guidance = costmap: plans made (times with profile only)
  StepProfile profile;          // with options.profile
};

// Per-step record. Pose arrays (x, y, theta, time, dynamic_*) have steps + 1 entries (the
// pose before every step and the final one); all others have one entry per step.
struct Trace {
  std::vector<double> x, y, theta, time;
  std::vector<double> v, omega, steer;
  std::vector<double> distance_front, distance_front_left, distance_front_right;
  std::vector<double> angle_goal, turn, distance_goal;
  std::vector<double> clearance;
  // With EpisodeOptions::trace_scan and the laser: steps x beams, row-major (sensor ranges).
  std::vector<double> scan;
  std::size_t scan_beams = 0;
  // With guidance = path or costmap: the look-ahead point the controller steered to, per step.
  std::vector<double> lookahead_x, lookahead_y;
  // (steps + 1) x num_dynamic, row-major: reference point x, y and angle.
  std::vector<double> dynamic_x, dynamic_y, dynamic_angle;
  std::size_t num_dynamic = 0;
  void clear();
  void reserve(std::size_t steps, std::size_t num_dynamic);
};

// The paper's Eq. 31, made precise (docs/sim.md, Cost): success t/t_ref + s/s_ref, failure
// 10 + 10 * remaining / s_ref, with s_ref = |goal - start|, t_ref = s_ref / v_max.
double episode_cost(const EpisodeResult& r, const Map& map, const RobotConfig& robot);
// CostMode::Barn: with OT = map.optimal_time (NaN: s_ref / v_max) and the challenge's metric
// m = OT / clip(time, 2 OT, 8 OT), a success costs 1 - 2 m (in [0, 0.75]) and a failure
// 1 + min(1, final_distance / s_ref) (in [1, 2]): every success beats every failure, faster
// successes are better, and a failure nearer the goal is better.
double episode_cost(const EpisodeResult& r, const Map& map, const RobotConfig& robot, CostMode mode);

// One episode advanced a control period at a time by whoever supplies the commands: the
// native loop (run_episode) or an external driver (e.g. a vector environment stepping many
// episodes in one call). reset() validates the options and starts at the map's start;
// observe() gives the controller inputs of the current state (computed once per step, so
// calling it again is free); step(cmd) applies the command for one period (clamped as
// documented), checks collision and goal, and records the trace. After done(), result()
// holds the metrics. Allocates nothing per step; the World and the trace must outlive the
// episode. Not thread-safe: one stepper per thread.
class EpisodeStepper {
 public:
  EpisodeStepper() = default;
  // Throws std::invalid_argument naming the first bad option (validate_options(o, map)).
  void reset(World& world, const EpisodeOptions& options, Trace* trace = nullptr);
  // What a controller needs at reset (map, robot, start, goal, heading).
  const EpisodeContext& context() const { return ctx_; }
  // The observation of the current state (after done(): of the final state). Needs reset().
  const Observation& observe();
  // Advances one control period with cmd (observe()s first if not yet done this step).
  // Returns done(). Does nothing once done().
  bool step(const Command& cmd);
  bool done() const { return done_; }
  int steps() const { return step_; }
  const Pose& pose() const { return q_; }
  // The episode's sensor (after reset()).
  const Sensor& sensor() const { return *sensor_; }
  // Distance from the robot's centre to the map's goal (not the look-ahead point) now.
  double goal_distance() const { return goal_distance_; }
  // The episode's metrics; complete once done() (before that: the metrics so far).
  const EpisodeResult& result() const { return res_; }
  // With guidance = costmap: the sensed costmap and the current path (else unused).
  const CostmapGuidance& sensed_guidance() const { return sensed_; }
  // run_episode's controller time, added to result().profile.control with profile on.
  void add_control_time(double seconds) { res_.profile.control += seconds; }

 private:
  void finish();
  World* world_ = nullptr;
  const Map* map_ = nullptr;
  EpisodeOptions o_;
  Trace* trace_ = nullptr;
  EpisodeContext ctx_;
  std::unique_ptr<Sensor> sensor_;  // made when the robot's sensor kind changes, configured at reset
  SafetyShield shield_;             // configured at reset; off unless robot.shield_horizon > 0
  const GuidancePath* path_ = nullptr;  // owned by the World (planned once per clearance)
  PathFollower follower_;
  double lookahead_ = 0.0;
  CostmapGuidance sensed_;      // guidance = costmap (its grid kept across resets)
  bool use_sensed_ = false;
  Observation obs_;
  EpisodeResult res_;
  Pose q_;
  double d0_ = 0.0;
  double goal_distance_ = 0.0;
  HeadingTrig trig_;              // sin, cos of the heading (the sweep's last arc; the front ray)
  ClearanceHint clearance_hint_;  // the last step's static clearance (World is shared: kept here)
  double prev_turn_ = 0.0, prev_v_ = 0.0, prev_omega_ = 0.0;
  int prev_front_ = kNoObstacle;
  // The drive model's state (DriveModel): the commands not yet executed (a ring of `latency`),
  // and the executed velocities the lag tracks from.
  Command pending_[kMaxLatency];
  int pending_head_ = 0;
  double exec_v_ = 0.0, exec_omega_ = 0.0;
  double lag_v_ = 0.0, lag_omega_ = 0.0;  // the lags' per-period factors (1 - exp(-dt / tau))
  double mean_v_ = 1.0, mean_omega_ = 1.0;  // and their means' over the period
  int clock_step_ = -1;                     // the step the clock started at (-1: not yet)
  // With sensor_hz: the last reading's tick, and the last period's start pose and executed motion
  // (the poses of readings taken during it).
  long long last_tick_ = -1;
  RayReadings last_rays_;
  const LaserScan* last_scan_ = nullptr;
  Pose period_q_;
  double period_v_ = 0.0, period_w_ = 0.0, period_vy_ = 0.0;
  double min_clear_ = 0.0, sum_clear_ = 0.0, sum_heading_ = 0.0, sum_domega_ = 0.0;
  int step_ = 0;
  bool done_ = true, observed_ = false, finished_ = false;
  // compute_time_per_step: wall-clock from reset to the end, over the steps (includes the
  // driver's time between steps, i.e. the controller's in run_episode).
  std::chrono::steady_clock::time_point t_start_;
  void record_pose(double t);
};

// Runs one episode from the map's start; resets the world and the controller first.
// Allocates nothing per step (a trace, if given, is reserved up front for up to 20000 steps).
// interrupt_check, if set, is called every 8 steps and may throw to abandon the episode
// (the Python binding checks for Ctrl-C there: core/interrupt.hpp).
EpisodeResult run_episode(World& world, Controller& controller, const EpisodeOptions& options,
                          Trace* trace = nullptr, const std::function<void()>& interrupt_check = {});

}  // namespace iaofc::sim
