// Membership: one interval type-2 membership function (MATLAB's type-2 notation).
// The upper MF is an ordinary type-1 shape; the lower MF is derived from it by a
// scale s in (0, 1] and a lag [lag_left, lag_right] in [0, 1) (see docs/fuzzy.md):
//     LMF(x) = s * max(0, (UMF(x) - lag(x)) / (1 - lag(x)))
// where lag(x) is lag_left left of the shape's core and lag_right right of it.
#pragma once
#include <limits>
#include <string>
#include <vector>

namespace iaofc::fuzzy {

// Every MF shape. Constant and Linear are Sugeno output terms (z = c, z = a.x + c).
enum class Shape {
  Gauss, Gauss2, GBell, Tri, Trap, Sig, DSig, PSig, S, Z, Pi, LinS, LinZ,
  Constant, Linear
};

// MATLAB name ("gaussmf", "trimf", ..., "constant", "linear").
const char* shape_name(Shape shape);
// Inverse of shape_name; throws std::invalid_argument for an unknown name.
Shape parse_shape(const std::string& name);
// Number of parameters a shape takes; Linear takes num_inputs + 1 (coefficients, then constant).
std::size_t shape_param_count(Shape shape, std::size_t num_inputs = 0);
// True for Constant and Linear (Sugeno consequents, not functions of the output value).
bool is_sugeno_shape(Shape shape);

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
  double upper(double x) const;
  // Lower membership from a known upper value at x (saves a second shape evaluation).
  double lower_from_upper(double x, double u) const {
    const double lag = x < core_left() ? lag_left : (x > core_right() ? lag_right : lag_left);
    const double v = (u - lag) / (1.0 - lag);
    return v > 0.0 ? scale * v : 0.0;
  }
  double lower(double x) const { return lower_from_upper(x, upper(x)); }

  // The core [left, right] that separates the two lag sides. +inf/-inf for one-sided
  // shapes (a rising shape is "left of its core" everywhere it is below 1).
  double core_left() const;
  double core_right() const;

  // Type-1 iff the lower MF equals the upper one.
  bool is_type1() const { return scale == 1.0 && lag_left == 0.0 && lag_right == 0.0; }

  // Throws std::invalid_argument "<where>: <problem>" if parameters are invalid for the shape.
  // `where` names the MF, e.g. "input 'DistanceFront', MF 'Low'".
  void validate(const std::string& where, std::size_t num_inputs = 0) const;
};

}  // namespace iaofc::fuzzy
