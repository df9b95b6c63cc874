// The unicycle robot (paper Eqs. 1-3): pose q = [x, y, theta], command u = [v, omega],
// integrated exactly over a control period (an arc, or a segment when omega = 0).
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "iaofc/core/options.hpp"
#include "iaofc/core/pi.hpp"
#include "iaofc/sim/body.hpp"
#include "iaofc/sim/sensors.hpp"

namespace iaofc::sim {

struct Pose {
  double x = 0.0, y = 0.0, theta = 0.0;  // map units, radians (counter-clockwise from +x)
};

// How the robot follows its (clamped, rate-limited) commands (docs/sim.md, "Drive"). The
// defaults are the paper's ideal drive: a command is executed exactly for its period.
struct DriveModel {
  bool reverse = false;    // v in [-v_max, v_max]; else [0, v_max]
  double tau_v = 0.0;      // first-order lag of the executed v behind the command, s (0: none)
  double tau_omega = 0.0;  // the same for omega
  int latency = 0;         // control periods between a command and the start of its execution
  // The skid's effective wheel separation over the one the drive controller assumes: the
  // executed omega is the tracked omega / slip (1: turns as commanded).
  double slip = 1.0;
  // A skid-steer does not turn about its centre (docs/sim.md, "Drive"). icr_offset: the x (ahead,
  // in the body frame) of the line its instantaneous centre of rotation lies on, so the centre
  // moves sideways at -icr_offset * omega (a turn in place circles the point icr_offset ahead).
  // drift_sigma: a seeded Gaussian velocity noise on the body's x and y axes, drawn per control
  // period with a standard deviation of drift_sigma * |omega| (m/s per rad/s: the wheels'
  // scrubbing on turns), keyed by (seed, step) like the sensor noise. 0 and 0: none.
  double icr_offset = 0.0;
  double drift_sigma = 0.0;
  bool skids() const { return icr_offset != 0.0 || drift_sigma != 0.0; }
  bool ideal() const {
    return !reverse && tau_v == 0.0 && tau_omega == 0.0 && latency == 0 && slip == 1.0 && !skids();
  }
};
constexpr int kMaxLatency = 16;  // control periods

// The paper's robot's radius (RobotConfig's default).
constexpr double kPaperRadius = 5.0;

// Physical robot and sensor geometry; defaults from docs/sim.md.
struct RobotConfig {
  double radius = kPaperRadius;  // disc radius
  double v_max = 30.0;           // units/s
  double omega_max = 2.0;        // rad/s
  double dt = 0.1;               // control period, s
  double ray_range = 100.0;      // from the rim
  double ray_angle_deg = 45.0;   // side rays at +/- this angle from the heading
  // Largest change of the command per second (the loop limits |dv| to v_accel * dt and
  // |d omega| to omega_accel * dt per period); infinity = none (the paper).
  double v_accel = HUGE_VAL;     // units/s^2
  double omega_accel = HUGE_VAL; // rad/s^2
  LaserConfig laser;             // off by default: the three rays
  // The sensor by kind (a name in sensor_kinds(), sensor.hpp); empty = "laser" if laser.beams > 0,
  // else "rays". sensor_options: the options of that kind, checked against its OptionSpecs
  // (rays and laser take none: their configuration is ray_range, ray_angle_deg and laser).
  std::string sensor;
  core::Options sensor_options;
  Footprint footprint;           // the body that collides: the disc of `radius` by default
  DriveModel drive;              // the ideal drive by default
  // The sensor's rate: a reading every 1 / sensor_hz s (at k / sensor_hz), the controller seeing
  // the latest one, taken from the pose the robot had then; 0 = a reading at every control step.
  double sensor_hz = 0.0;
  // The fuzzy controllers' speed law for this episode (FuzzyController's SpeedLaw), so a
  // robot preset or a tuning run can set it for controllers read from .fis files (which do
  // not carry it); NaN = each controller's own. Other controllers ignore them.
  double slow_distance = NAN;
  double min_fraction = NAN;
  // The safety shield (shield.hpp): each command's sweep checked against the scan for this many
  // seconds ahead (0: off), the body inflated by shield_margin, backing at shield_reverse (when
  // the drive may reverse; 0: never) as one of its replacements.
  double shield_horizon = 0.0;  // s
  double shield_margin = 0.02;  // map units
  double shield_reverse = 0.2;  // map units / s
  double shield_escape = 0.0;   // map units backed once every forward candidate hits (0: one period)
};

// Wraps an angle to [-pi, pi).
inline double wrap_angle(double a) {
  using core::kPi;
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a - kPi;
}

// sin and cos of a heading, kept by a caller that needs them again (HeadingTrig::of checks the
// angle bit for bit, so a stale one is never used).
struct HeadingTrig {
  bool valid = false;
  double theta = 0.0, sin = 0.0, cos = 0.0;
  bool of(double a) const {
    std::uint64_t x, y;
    std::memcpy(&x, &a, sizeof x);
    std::memcpy(&y, &theta, sizeof y);
    return valid && x == y;
  }
};

// Exact solution of x' = v cos(theta), y' = v sin(theta), theta' = omega after time t.
// theta is not wrapped (the trace keeps the continuous heading).
// sin_q, cos_q: sin(q.theta) and cos(q.theta), for callers that integrate several arcs from
// the same pose (the collision sweep's sub-steps): the same operations as the overload
// below, so the same bits.
// trig, if given, receives sin and cos of out.theta when this computed them (the arc case).
inline Pose integrate_unicycle(const Pose& q, double sin_q, double cos_q, double v, double omega, double t,
                               HeadingTrig* trig = nullptr) {
  const double dth = omega * t;
  Pose out;
  out.theta = q.theta + dth;
  if (std::abs(dth) < 1e-9) {
    // Second-order series of the arc, exact to rounding for tiny turns.
    const double mid = q.theta + 0.5 * dth;
    out.x = q.x + v * t * std::cos(mid);
    out.y = q.y + v * t * std::sin(mid);
    if (trig) trig->valid = false;
  } else {
    const double r = v / omega;
    const double s = std::sin(out.theta), c = std::cos(out.theta);
    out.x = q.x + r * (s - sin_q);
    out.y = q.y - r * (c - cos_q);
    if (trig) *trig = HeadingTrig{true, out.theta, s, c};
  }
  return out;
}

inline Pose integrate_unicycle(const Pose& q, double v, double omega, double t) {
  const double dth = omega * t;
  if (std::abs(dth) < 1e-9) return integrate_unicycle(q, 0.0, 0.0, v, omega, t);
  return integrate_unicycle(q, std::sin(q.theta), std::cos(q.theta), v, omega, t);
}

// The rigid motion of a constant body velocity (v ahead, vy to the left, omega) for time t: the
// centre moves like a unicycle heading phi = atan2(vy, v) off the body's heading at speed
// hypot(v, vy), the body turning by omega * t. vy = 0 is integrate_unicycle (the same bits).
// sin_q, cos_q: of q.theta (used only when vy = 0, as integrate_unicycle's).
inline Pose integrate_planar(const Pose& q, double sin_q, double cos_q, double v, double vy, double omega, double t,
                             HeadingTrig* trig = nullptr) {
  if (vy == 0.0) return integrate_unicycle(q, sin_q, cos_q, v, omega, t, trig);
  const double phi = std::atan2(vy, v);
  const Pose a{q.x, q.y, q.theta + phi};
  Pose out = std::abs(omega * t) < 1e-9 ? integrate_unicycle(a, 0.0, 0.0, std::hypot(v, vy), omega, t)
                                        : integrate_unicycle(a, std::sin(a.theta), std::cos(a.theta),
                                                             std::hypot(v, vy), omega, t);
  out.theta = q.theta + omega * t;
  if (trig) trig->valid = false;  // sin and cos of a.theta's arc, not of the body's heading
  return out;
}

inline Pose integrate_planar(const Pose& q, double v, double vy, double omega, double t) {
  if (vy == 0.0) return integrate_unicycle(q, v, omega, t);
  return integrate_planar(q, 0.0, 0.0, v, vy, omega, t);
}

}  // namespace iaofc::sim
