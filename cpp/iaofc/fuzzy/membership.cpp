#include "iaofc/fuzzy/membership.hpp"

#include <cmath>
#include <stdexcept>

#include "iaofc/core/number_text.hpp"

namespace iaofc::fuzzy {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string fmt(double v) { return core::number_text(v, core::kRoundTripDigits); }
}  // namespace

// The core splits the two lag sides. Shapes that need not reach 1 between two centres
// (gauss2mf with c1 > c2, dsigmf, psigmf) split at the midpoint of their centres.
double core_left_of(Shape shape, const double* p) {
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

double core_right_of(Shape shape, const double* p) {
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
    else if (std::abs(params[i]) > kMaxMagnitude)
      fail("parameter " + std::to_string(i + 1) + " must be within [-1e150, 1e150], got " + fmt(params[i]));
  if (!(scale > 0.0 && scale <= 1.0)) fail("lower scale must be in (0, 1], got " + fmt(scale));
  if (!(lag_left >= 0.0 && lag_left < 1.0)) fail("lower lag must be in [0, 1), got " + fmt(lag_left));
  if (!(lag_right >= 0.0 && lag_right < 1.0))
    fail("lower lag must be in [0, 1), got " + fmt(lag_right));
  const double* p = params.data();
  auto positive = [&](int i, const char* what) {
    if (!(p[i] > 0.0)) fail(std::string(what) + " must be > 0, got " + fmt(p[i]));
  };
  // Ordered feet (trimf, trapmf, pimf, smf, zmf, linsmf, linzmf): "a <= b <= c" from the table.
  const ShapeInfo& info = shape_info(shape);
  for (std::size_t i = 1; i < info.ordered_feet; ++i)
    if (p[i - 1] > p[i]) {
      std::string order = info.param_names[0];
      for (std::size_t k = 1; k < info.ordered_feet; ++k) order += std::string(" <= ") + info.param_names[k];
      fail(std::string(info.name) + " parameters must satisfy " + order + ", got " + fmt(p[i - 1]) + " > " +
           fmt(p[i]));
    }
  // The shapes' own domains (MATLAB's formulas divide by these).
  switch (shape) {
    case Shape::Gauss: positive(0, "sigma"); break;
    case Shape::Gauss2: positive(0, "sigma1"); positive(2, "sigma2"); break;
    case Shape::GBell:
      if (p[0] == 0.0) fail("gbellmf width a must be non-zero, got 0");
      positive(1, "gbellmf slope b");
      break;
    case Shape::Tri: if (p[0] == p[2]) fail("trimf has zero width (a == c)"); break;
    default: break;
  }
}

}  // namespace iaofc::fuzzy
