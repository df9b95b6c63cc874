#include "iaofc/sim/keyframe_path.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "iaofc/core/number_text.hpp"

namespace iaofc::sim {
using core::number_text;
namespace {

// Gazebo returns keyframe i itself when the segment parameter is this close to 0
// (ignition::math::equal's default tolerance).
constexpr double kKeyTolerance = 1e-6;

// Largest |f'(u)| on [0, 1] for one coordinate of a Hermite segment: f'(u) = a u^2 + b u + c.
double peak_rate(double a, double b, double c) {
  double m = std::max(std::abs(c), std::abs(a + b + c));
  if (a != 0.0) {
    const double u = -b / (2 * a);
    if (u > 0.0 && u < 1.0) m = std::max(m, std::abs((a * u + b) * u + c));
  }
  return m;
}

}  // namespace

KeyframePath::KeyframePath(std::vector<Keyframe> keys, double duration)
    : keys_(std::move(keys)), duration_(duration) {
  const std::size_t n = keys_.size();
  if (n < 2) throw std::invalid_argument("keyframes: needs at least 2, got " + std::to_string(n));
  if (n > kMaxKeyframes)
    throw std::invalid_argument("keyframes: at most " + std::to_string(kMaxKeyframes) + ", got " + std::to_string(n));
  for (std::size_t k = 0; k < n; ++k) {
    const std::string at = "keyframes[" + std::to_string(k) + "]";
    const Keyframe& f = keys_[k];
    if (!std::isfinite(f.t)) throw std::invalid_argument(at + ".t: not finite");
    if (!std::isfinite(f.p.x) || !std::isfinite(f.p.y)) throw std::invalid_argument(at + ": position not finite");
    if (k == 0 && f.t != 0.0) throw std::invalid_argument(at + ".t: the first keyframe must be at t = 0, got " + number_text(f.t));
    if (k > 0 && !(f.t > keys_[k - 1].t))
      throw std::invalid_argument(at + ".t: times must increase strictly, got " + number_text(f.t) + " after " +
                                  number_text(keys_[k - 1].t));
  }
  if (!std::isfinite(duration_) || !(duration_ >= keys_.back().t) || !(duration_ > 0))
    throw std::invalid_argument("duration: must be finite and at least the last keyframe's time " +
                                number_text(keys_.back().t) + ", got " + number_text(duration_));
  if (duration_ > 1e6) throw std::invalid_argument("duration: at most 1e6 s, got " + number_text(duration_));

  // Catmull-Rom tangents by index, tension 0 (ignition::math::Spline::RecalcTangents).
  const Vec2 first = keys_.front().p, last = keys_.back().p;
  closed_ = std::abs(first.x - last.x) <= kClosedPathTolerance && std::abs(first.y - last.y) <= kClosedPathTolerance;
  tangent_.resize(n);
  for (std::size_t k = 1; k + 1 < n; ++k) tangent_[k] = 0.5 * (keys_[k + 1].p - keys_[k - 1].p);
  if (closed_) {
    tangent_[0] = tangent_[n - 1] = 0.5 * (keys_[1].p - keys_[n - 2].p);
  } else {
    tangent_[0] = 0.5 * (keys_[1].p - keys_[0].p);
    tangent_[n - 1] = 0.5 * (keys_[n - 1].p - keys_[n - 2].p);
  }

  times_.resize(n);
  for (std::size_t k = 0; k < n; ++k) times_[k] = keys_[k].t;
  cubic_.resize(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    // h00 p0 + h10 m0 + h01 p1 + h11 m1 in powers of u.
    const Vec2 p0 = keys_[k].p, p1 = keys_[k + 1].p, m0 = tangent_[k], m1 = tangent_[k + 1];
    cubic_[k] = Cubic{p0, m0, -3.0 * p0 - 2.0 * m0 + 3.0 * p1 - 1.0 * m1, 2.0 * p0 + m0 - 2.0 * p1 + m1,
                      1.0 / (keys_[k + 1].t - keys_[k].t)};
  }

  // p'(u) = (6u^2 - 6u)(p0 - p1) + (3u^2 - 4u + 1) m0 + (3u^2 - 2u) m1, per unit of u.
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const Vec2 d = keys_[k].p - keys_[k + 1].p, m0 = tangent_[k], m1 = tangent_[k + 1];
    const Vec2 a = 6.0 * d + 3.0 * m0 + 3.0 * m1, b = -6.0 * d - 4.0 * m0 - 2.0 * m1, c = m0;
    const double rate = std::hypot(peak_rate(a.x, b.x, c.x), peak_rate(a.y, b.y, c.y));
    max_speed_ = std::max(max_speed_, rate / (keys_[k + 1].t - keys_[k].t));
  }
}

Vec2 KeyframePath::position(double t) const {
  double tau = t;
  if (!(tau >= 0.0 && tau < duration_)) {  // off the first loop: t mod duration
    tau = t - std::floor(t / duration_) * duration_;
    if (tau < 0.0) tau += duration_;  // the rounding of the product, either way
    if (tau >= duration_) tau -= duration_;
  }
  // The first keyframe at or after tau (lower bound) ends tau's segment.
  const double* times = times_.data();
  const std::size_t n = times_.size();
  std::size_t lo = 0, len = n;
  while (len > 0) {  // branch-light lower bound over a few dozen keys at most
    const std::size_t half = len / 2;
    if (times[lo + half] < tau) {
      lo += half + 1;
      len -= half + 1;
    } else {
      len = half;
    }
  }
  // Past the last keyframe (a duration longer than the keys): Gazebo holds the last one.
  if (lo == n) return keys_.back().p;
  if (lo == 0 || times[lo] == tau) return keys_[lo].p;
  const std::size_t i = lo - 1;
  const Cubic& c = cubic_[i];
  const double u = (tau - times[i]) * c.inv_dt;
  if (u <= kKeyTolerance) return keys_[i].p;  // u > 0 here
  return c.c0 + u * (c.c1 + u * (c.c2 + u * c.c3));
}

}  // namespace iaofc::sim
