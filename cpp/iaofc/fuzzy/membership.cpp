#include "iaofc/fuzzy/membership.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace iaofc::fuzzy {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

struct ShapeInfo {
  Shape shape;
  const char* name;
  std::size_t count;  // 0 for Linear (depends on inputs)
};
constexpr ShapeInfo kShapes[] = {
    {Shape::Gauss, "gaussmf", 2},   {Shape::Gauss2, "gauss2mf", 4}, {Shape::GBell, "gbellmf", 3},
    {Shape::Tri, "trimf", 3},       {Shape::Trap, "trapmf", 4},     {Shape::Sig, "sigmf", 2},
    {Shape::DSig, "dsigmf", 4},     {Shape::PSig, "psigmf", 4},     {Shape::S, "smf", 2},
    {Shape::Z, "zmf", 2},           {Shape::Pi, "pimf", 4},         {Shape::LinS, "linsmf", 2},
    {Shape::LinZ, "linzmf", 2},     {Shape::Constant, "constant", 1}, {Shape::Linear, "linear", 0},
};

inline double gauss(double x, double sigma, double c) {
  const double d = (x - c) / sigma;
  return std::exp(-0.5 * d * d);
}
inline double sig(double x, double a, double c) { return 1.0 / (1.0 + std::exp(-a * (x - c))); }

// MATLAB smf / zmf (a <= b; a == b is a step at a).
inline double smf(double x, double a, double b) {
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
inline double zmf(double x, double a, double b) { return 1.0 - smf(x, a, b); }

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}
}  // namespace

const char* shape_name(Shape shape) {
  for (const auto& s : kShapes)
    if (s.shape == shape) return s.name;
  return "?";
}

Shape parse_shape(const std::string& name) {
  for (const auto& s : kShapes)
    if (name == s.name) return s.shape;
  throw std::invalid_argument("unknown MF shape '" + name +
                              "' (expected gaussmf, gauss2mf, gbellmf, trimf, trapmf, sigmf, "
                              "dsigmf, psigmf, smf, zmf, pimf, linsmf, linzmf, constant, linear)");
}

std::size_t shape_param_count(Shape shape, std::size_t num_inputs) {
  if (shape == Shape::Linear) return num_inputs + 1;
  for (const auto& s : kShapes)
    if (s.shape == shape) return s.count;
  return 0;
}

bool is_sugeno_shape(Shape shape) { return shape == Shape::Constant || shape == Shape::Linear; }

double Membership::upper(double x) const {
  const double* p = params.data();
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

// The core splits the two lag sides. Shapes that need not reach 1 between two centres
// (gauss2mf with c1 > c2, dsigmf, psigmf) split at the midpoint of their centres.
double Membership::core_left() const {
  const double* p = params.data();
  switch (shape) {
    case Shape::Gauss: return p[1];
    case Shape::Gauss2: return p[1] <= p[3] ? p[1] : 0.5 * (p[1] + p[3]);
    case Shape::GBell: return p[2];
    case Shape::Tri: return p[1];
    case Shape::Trap: return p[1];
    case Shape::Sig: return p[0] >= 0.0 ? kInf : -kInf;
    case Shape::DSig:
    case Shape::PSig: return 0.5 * (p[1] + p[3]);
    case Shape::S: return p[1];
    case Shape::Z: return -kInf;
    case Shape::Pi: return p[1];
    case Shape::LinS: return p[1];
    case Shape::LinZ: return -kInf;
    default: return 0.0;
  }
}

double Membership::core_right() const {
  const double* p = params.data();
  switch (shape) {
    case Shape::Gauss: return p[1];
    case Shape::Gauss2: return p[1] <= p[3] ? p[3] : 0.5 * (p[1] + p[3]);
    case Shape::GBell: return p[2];
    case Shape::Tri: return p[1];
    case Shape::Trap: return p[2];
    case Shape::Sig: return p[0] >= 0.0 ? kInf : -kInf;
    case Shape::DSig:
    case Shape::PSig: return 0.5 * (p[1] + p[3]);
    case Shape::S: return kInf;
    case Shape::Z: return p[0];
    case Shape::Pi: return p[2];
    case Shape::LinS: return kInf;
    case Shape::LinZ: return p[0];
    default: return 0.0;
  }
}

void Membership::validate(const std::string& where, std::size_t num_inputs) const {
  auto fail = [&](const std::string& what) { throw std::invalid_argument(where + ": " + what); };
  const std::size_t want = shape_param_count(shape, num_inputs);
  if (params.size() != want)
    fail(std::string(shape_name(shape)) + " takes " + std::to_string(want) + " parameters, got " +
         std::to_string(params.size()));
  for (std::size_t i = 0; i < params.size(); ++i)
    if (!std::isfinite(params[i]))
      fail("parameter " + std::to_string(i + 1) + " must be finite, got " + fmt(params[i]));
  if (!(scale > 0.0 && scale <= 1.0)) fail("lower scale must be in (0, 1], got " + fmt(scale));
  if (!(lag_left >= 0.0 && lag_left < 1.0)) fail("lower lag must be in [0, 1), got " + fmt(lag_left));
  if (!(lag_right >= 0.0 && lag_right < 1.0))
    fail("lower lag must be in [0, 1), got " + fmt(lag_right));
  const double* p = params.data();
  auto positive = [&](int i, const char* what) {
    if (!(p[i] > 0.0)) fail(std::string(what) + " must be > 0, got " + fmt(p[i]));
  };
  auto sorted = [&](std::size_t n, const char* names) {
    for (std::size_t i = 1; i < n; ++i)
      if (p[i - 1] > p[i])
        fail(std::string(shape_name(shape)) + " parameters must satisfy " + names + ", got " +
             fmt(p[i - 1]) + " > " + fmt(p[i]));
  };
  switch (shape) {
    case Shape::Gauss: positive(0, "sigma"); break;
    case Shape::Gauss2: positive(0, "sigma1"); positive(2, "sigma2"); break;
    case Shape::GBell:
      if (p[0] == 0.0) fail("gbellmf width a must be non-zero, got 0");
      positive(1, "gbellmf slope b");
      break;
    case Shape::Tri: sorted(3, "a <= b <= c"); if (p[0] == p[2]) fail("trimf has zero width (a == c)"); break;
    case Shape::Trap: sorted(4, "a <= b <= c <= d"); break;
    case Shape::Pi: sorted(4, "a <= b <= c <= d"); break;
    case Shape::S:
    case Shape::Z:
    case Shape::LinS:
    case Shape::LinZ: sorted(2, "a <= b"); break;
    default: break;
  }
}

}  // namespace iaofc::fuzzy
