#include "iaofc/sim/robot_presets.hpp"

#include <stdexcept>

namespace iaofc::sim {
namespace {

// What both Jackals share: 20 Hz control, the fuzzy inputs' 2.5 m reading range, BARN's 1 m
// success radius and 100 s limit, the path guidance's lengths in metres.
EpisodeOptions jackal_common() {
  EpisodeOptions o;
  RobotConfig& r = o.robot;
  r.radius = 0.267;
  r.v_max = 2.0;
  r.dt = 0.05;
  r.ray_range = 2.5;
  r.ray_angle_deg = 45.0;
  r.laser.fov_deg = 270.0;
  r.laser.range = 30.0;
  o.goal_tolerance = 1.0;
  o.max_steps = 2000;  // 100 s at 20 Hz
  o.guidance.lookahead = 1.5;
  o.guidance.margin = 0.05;
  o.guidance.resolution = 0.05;
  return o;
}

std::vector<RobotPreset> make_presets() {
  std::vector<RobotPreset> out;
  out.push_back({"paper", "the paper's robot: a disc of radius 5, 30 units/s, 2 rad/s, three rays", EpisodeOptions{}});

  EpisodeOptions j = jackal_common();
  // The circumscribed disc of a 0.42 x 0.33 m footprint, the move_base baseline's speed
  // limits (omega 2 rad/s, 10 m/s^2, 20 rad/s^2), a 1081-beam laser 0.12 m ahead, 2 cm noise.
  j.robot.omega_max = 2.0;
  j.robot.v_accel = 10.0;
  j.robot.omega_accel = 20.0;
  j.robot.laser.beams = 1081;
  j.robot.laser.offset = 0.12;
  j.noise.sigma = 0.008;  // 2 cm over ray_range 2.5
  out.push_back({"jackal", "BARN's Jackal as a 0.267 m disc with an ideal drive and 1081 beams (iaofc's BARN protocol)", j});

  EpisodeOptions c = jackal_common();
  RobotConfig& r = c.robot;
  r.footprint = jackal_footprint();  // the URDF's chassis and wheels
  // control.yaml's diff-drive limits; reverse allowed.
  r.omega_max = 4.0;
  r.v_accel = 20.0;
  r.omega_accel = 25.0;
  r.drive.reverse = true;
  // Velocity tracking (docs/sim.md, "Drive": the defaults' reasons): 0.1 s lags, one period of
  // latency, turns as commanded (the controller's wheel_separation_multiplier compensates the skid).
  r.drive.tau_v = 0.1;
  r.drive.tau_omega = 0.1;
  r.drive.latency = 1;
  r.drive.slip = 1.0;
  // The simulated Hokuyo UST-10: 720 beams over 270 degrees, 30 m, sigma 1 mm, 0.055 m ahead.
  r.laser.beams = 720;
  r.laser.offset = 0.055;
  r.sensor_hz = 50.0;  // the UST-10's update rate; control stays at 20 Hz
  c.noise.sigma = 0.001 / 2.5;  // 1 mm over ray_range
  c.clock_distance = 0.1;       // run.py
  out.push_back({"jackal_challenge",
                 "BARN's Jackal as the challenge runs it: chassis and wheels, control.yaml's drive limits with "
                 "lag and latency, the UST-10 (720 beams, 1 mm), the clock from 0.1 m", c});

  // The same with the skid's centre of rotation 0.05 m ahead of the centre: the drift with which
  // iaofc's move_base matches the challenge's Gazebo log (calibrated on train worlds, docs/barn.md).
  EpisodeOptions k = c;
  k.robot.drive.icr_offset = 0.05;
  out.push_back({"jackal_challenge_skid",
                 "jackal_challenge with the skid's centre of rotation 0.05 m ahead (icr_offset), calibrated on BARN "
                 "train worlds against move_base's Gazebo log", k});

  // ROBOTIS's TurtleBot3 Burger (turtlebot3_description's URDF and Gazebo model, the
  // turtlebot3_navigation parameters; docs/sim.md, "The TurtleBot3 Burger").
  EpisodeOptions b;
  RobotConfig& t = b.robot;
  t.radius = 0.124;  // circumscribes the 0.140 m chassis box centred 0.032 m behind the axle
  t.v_max = 0.22;
  t.omega_max = 2.84;
  t.v_accel = 2.5;
  t.omega_accel = 3.2;
  t.dt = 0.1;  // controller_frequency 10 Hz
  t.ray_range = 1.0;
  t.ray_angle_deg = 45.0;
  // The LDS-01 as Gazebo simulates it: 360 samples over the full turn, 3.5 m, sigma 1 cm, on
  // the chassis centre (0.032 m behind the axle), 5 Hz.
  t.laser.beams = 360;
  t.laser.fov_deg = 360.0;
  t.laser.range = 3.5;
  t.laser.offset = -0.032;
  t.sensor_hz = 5.0;
  b.noise.sigma = 0.01;  // 1 cm over ray_range 1 m
  b.goal_tolerance = 0.25;
  b.max_steps = 1200;  // 120 s at 10 Hz
  b.guidance.lookahead = 0.6;
  b.guidance.margin = 0.05;
  b.guidance.resolution = 0.05;
  b.guidance.obstacle_range = 3.0;
  b.guidance.raytrace_range = 3.5;
  b.guidance.inflation_radius = 0.2;
  b.guidance.cost_scaling_factor = 20.0;
  out.push_back({"turtlebot3_burger",
                 "ROBOTIS's TurtleBot3 Burger: a 0.124 m disc, 0.22 m/s, 2.84 rad/s, the LDS-01 (360 beams, 360 degrees, "
                 "3.5 m, 1 cm) at 5 Hz, 10 Hz control", b});
  return out;
}

}  // namespace

const std::vector<RobotPreset>& robot_presets() {
  static const std::vector<RobotPreset> presets = make_presets();
  return presets;
}

const RobotPreset& robot_preset(const std::string& name) {
  std::string names;
  for (const RobotPreset& p : robot_presets()) {
    if (p.name == name) return p;
    names += (names.empty() ? "" : ", ") + p.name;
  }
  throw std::invalid_argument("robot: expected one of " + names + ", got '" + name + "'");
}

}  // namespace iaofc::sim
