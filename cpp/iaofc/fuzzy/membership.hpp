// Membership: one interval type-2 membership function (MATLAB's type-2 notation).
// The upper MF is an ordinary type-1 shape; the lower MF is derived from it by a
// scale s in (0, 1] and a lag [lag_left, lag_right] in [0, 1) (see docs/fuzzy.md):
//     LMF(x) = s * max(0, (UMF(x) - lag(x)) / (1 - lag(x)))
// where lag(x) is lag_left left of the shape's core and lag_right right of it.
#pragma once
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "iaofc/fuzzy/shape_info.hpp"

namespace iaofc::fuzzy {

// Largest magnitude accepted for MF parameters and variable ranges. With |parameters| and
// |range ends| at most 1e150, no shape function, output grid, centroid or type-reduction sum
// can overflow (or form inf - inf, 0 * inf) for any finite input: x - c stays finite for
// every finite x, and the sums stay far below DBL_MAX.
constexpr double kMaxMagnitude = 1e150;

// The shape functions on raw parameters (used by Membership and by FuzzySystem's compiled
// input terms). upper_membership assumes validated parameters.
inline double upper_membership(Shape shape, const double* params, double x);
double core_left_of(Shape shape, const double* params);
double core_right_of(Shape shape, const double* params);

struct Membership {
  Shape shape = Shape::Gauss;
  std::vector<double> params;  // upper MF parameters, MATLAB order
  double scale = 1.0;          // peak of the lower MF, (0, 1]
  double lag_left = 0.0;       // UMF level where the LMF starts rising, left of the core, [0, 1)
  double lag_right = 0.0;      // same, right of the core

  Membership() = default;
  Membership(Shape s, std::vector<double> p, double scale_ = 1.0, double lag_l = 0.0,
             double lag_r = 0.0)
      : shape(s), params(std::move(p)), scale(scale_), lag_left(lag_l), lag_right(lag_r) {}

  // Upper membership (the type-1 shape). Assumes validated parameters.
  double upper(double x) const { return upper_membership(shape, params.data(), x); }
  // Lower membership from a known upper value at x (saves a second shape evaluation).
  double lower_from_upper(double x, double u) const {
    const double lag = x < core_left() ? lag_left : (x > core_right() ? lag_right : lag_left);
    const double v = (u - lag) / (1.0 - lag);
    return v > 0.0 ? scale * v : 0.0;
  }
  double lower(double x) const { return lower_from_upper(x, upper(x)); }

  // The core [left, right] that separates the two lag sides. +inf/-inf for one-sided
  // shapes (a rising shape is "left of its core" everywhere it is below 1).
  double core_left() const { return core_left_of(shape, params.data()); }
  double core_right() const { return core_right_of(shape, params.data()); }

  // Type-1 iff the lower MF equals the upper one.
  bool is_type1() const { return scale == 1.0 && lag_left == 0.0 && lag_right == 0.0; }

  // Throws std::invalid_argument "<where>: <problem>" if parameters are invalid for the shape.
  // `where` names the MF, e.g. "input 'DistanceFront', MF 'Low'".
  void validate(const std::string& where, std::size_t num_inputs = 0) const;
};

// ---- shape functions (inline: they are the inner loop of fuzzification) ----
namespace detail {
inline double gauss(double x, double sigma, double c) {
  const double d = (x - c) / sigma;
  return std::exp(-0.5 * d * d);
}
inline double sig(double x, double a, double c) { return 1.0 / (1.0 + std::exp(-a * (x - c))); }

// MATLAB smf / zmf (a <= b). At a == b MATLAB's definition is a step that takes the
// value 1 at the step point itself: smf = (x >= (a + b)/2), zmf = (x <= (a + b)/2).
inline double smf(double x, double a, double b) {
  if (!(a < b)) return x >= 0.5 * (a + b) ? 1.0 : 0.0;
  if (x <= a) return 0.0;
  if (x >= b) return 1.0;
  const double m = 0.5 * (a + b);
  if (x <= m) {
    const double t = (x - a) / (b - a);
    return 2.0 * t * t;
  }
  const double t = (x - b) / (b - a);
  return 1.0 - 2.0 * t * t;
}
inline double zmf(double x, double a, double b) {
  if (!(a < b)) return x <= 0.5 * (a + b) ? 1.0 : 0.0;
  if (x <= a) return 1.0;
  if (x >= b) return 0.0;
  const double m = 0.5 * (a + b);
  if (x <= m) {
    const double t = (x - a) / (b - a);
    return 1.0 - 2.0 * t * t;
  }
  const double t = (b - x) / (b - a);
  return 2.0 * t * t;
}

}  // namespace detail

inline double upper_membership(Shape shape, const double* p, double x) {
  using namespace detail;
  switch (shape) {
    case Shape::Gauss:
      return gauss(x, p[0], p[1]);
    case Shape::Gauss2: {
      const double f1 = x < p[1] ? gauss(x, p[0], p[1]) : 1.0;
      const double f2 = x > p[3] ? gauss(x, p[2], p[3]) : 1.0;
      return f1 * f2;
    }
    case Shape::GBell: {
      const double t = std::abs((x - p[2]) / p[0]);
      return 1.0 / (1.0 + std::pow(t, 2.0 * p[1]));
    }
    case Shape::Tri: {
      const double a = p[0], b = p[1], c = p[2];
      if (x < b) return (x <= a) ? 0.0 : (x - a) / (b - a);
      if (x > b) return (x >= c) ? 0.0 : (c - x) / (c - b);
      return 1.0;
    }
    case Shape::Trap: {
      const double a = p[0], b = p[1], c = p[2], d = p[3];
      if (x < b) return (x <= a) ? 0.0 : (x - a) / (b - a);
      if (x > c) return (x >= d) ? 0.0 : (d - x) / (d - c);
      return 1.0;
    }
    case Shape::Sig:
      return sig(x, p[0], p[1]);
    case Shape::DSig:
      return std::abs(sig(x, p[0], p[1]) - sig(x, p[2], p[3]));
    case Shape::PSig:
      return sig(x, p[0], p[1]) * sig(x, p[2], p[3]);
    case Shape::S:
      return smf(x, p[0], p[1]);
    case Shape::Z:
      return zmf(x, p[0], p[1]);
    case Shape::Pi:
      return smf(x, p[0], p[1]) * zmf(x, p[2], p[3]);
    case Shape::LinS:
      if (x <= p[0]) return x < p[0] || p[0] < p[1] ? 0.0 : 1.0;
      return x >= p[1] ? 1.0 : (x - p[0]) / (p[1] - p[0]);
    case Shape::LinZ:
      if (x >= p[1]) return x > p[1] || p[0] < p[1] ? 0.0 : 1.0;
      return x <= p[0] ? 1.0 : (p[1] - x) / (p[1] - p[0]);
    case Shape::Constant:
    case Shape::Linear:
      return 0.0;  // not functions of the output value; Sugeno evaluates them itself
  }
  return 0.0;
}

}  // namespace iaofc::fuzzy
