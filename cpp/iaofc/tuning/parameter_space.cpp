#include "iaofc/tuning/parameter_space.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace iaofc::tuning {
namespace {

using fuzzy::Membership;
using fuzzy::ParamRole;
using fuzzy::Shape;
using fuzzy::ShapeInfo;
using fuzzy::VariableKind;

// A shape is tuned when its parameter count is its own (fuzzy::kShapeTable); Sugeno Linear
// terms (num_inputs + 1 coefficients, no natural bounds) are not.
bool is_tunable(const ShapeInfo& info) { return info.num_params > 0; }

// Bounds relative to the variable's range [lo, hi] of width w. Wide enough for the paper's
// Tables 1 and 7 (e.g. Turn.Left.a = -1.8 on [-1, 1]); a sigmoid keeps its direction.
void role_bounds(ParamRole r, double lo, double hi, double base_value, double& lb, double& ub) {
  const double w = hi - lo;
  switch (r) {
    case ParamRole::Position: lb = lo - 0.5 * w; ub = hi + 0.5 * w; break;
    case ParamRole::Width: lb = 0.005 * w; ub = 0.5 * w; break;
    case ParamRole::Exponent: lb = 0.5; ub = 10.0; break;
    case ParamRole::Slope:
      if (base_value < 0) { lb = -100.0 / w; ub = -2.0 / w; }
      else { lb = 2.0 / w; ub = 100.0 / w; }
      break;
  }
}

constexpr double kScaleMin = 0.05;  // a lower MF scaled to almost nothing carries no information
constexpr double kLagMax = 0.95;    // lag must stay < 1 (LMF divides by 1 - lag)

inline double clip(double v, double lb, double ub) {
  if (std::isnan(v)) return 0.5 * (lb + ub);
  return v < lb ? lb : (v > ub ? ub : v);
}

}  // namespace

bool glob_match(const std::string& p, const std::string& s) {
  // Iterative matcher with one backtrack point for the last '*'.
  std::size_t i = 0, j = 0, star = std::string::npos, mark = 0;
  while (j < s.size()) {
    if (i < p.size() && (p[i] == '?' || p[i] == s[j])) { ++i; ++j; }
    else if (i < p.size() && p[i] == '*') { star = i++; mark = j; }
    else if (star != std::string::npos) { i = star + 1; j = ++mark; }
    else return false;
  }
  while (i < p.size() && p[i] == '*') ++i;
  return i == p.size();
}

Selection Selection::parse(const std::string& spec, const std::vector<std::string>& freeze,
                           bool split_lag, double radius) {
  if (!(radius >= 0.0 && radius <= 1.0))
    throw std::invalid_argument("radius must be in [0, 1] (0 = the full bounds), got " +
                                std::to_string(radius));
  Selection sel;
  sel.freeze = freeze;
  sel.split_lag = split_lag;
  sel.radius = radius;
  bool any_kind = false, any_side = false, upper = false, lower = false, inputs = false, outputs = false;
  std::stringstream ss(spec);
  std::string tok;
  int count = 0;
  while (std::getline(ss, tok, ',')) {
    tok.erase(0, tok.find_first_not_of(" \t"));
    tok.erase(tok.find_last_not_of(" \t") + 1);
    if (tok.empty()) continue;
    ++count;
    if (tok == "all") continue;
    if (tok == "upper") { upper = any_kind = true; }
    else if (tok == "lower") { lower = any_kind = true; }
    else if (tok == "inputs" || tok == "input") { inputs = any_side = true; }
    else if (tok == "outputs" || tok == "output") { outputs = any_side = true; }
    else sel.only.push_back(tok);
  }
  if (count == 0)
    throw std::invalid_argument("tune: empty selection; use 'all', 'upper', 'lower', 'inputs', "
                                "'outputs' or name patterns");
  if (any_kind) { sel.upper = upper; sel.lower = lower; }
  if (any_side) { sel.inputs = inputs; sel.outputs = outputs; }
  return sel;
}

ParameterSpace::ParameterSpace(const fuzzy::FuzzySystem& base, const Selection& sel) : base_(base) {
  for (const auto& at : base_.mf_locations()) {
    const fuzzy::Variable& var = base_.variable(at.kind, at.variable);
    const Membership& mf = base_.mf(at);
    const ShapeInfo& info = fuzzy::shape_info(mf.shape);
    if (!is_tunable(info)) continue;
    const std::string prefix = var.name + "." + var.terms[at.term].name + ".";
    MfSlot slot{at, static_cast<int>(all_.size()), 0};
    for (std::size_t k = 0; k < info.num_params; ++k) {
      Parameter p{prefix + info.param_names[k], at, ParamKind::Upper, static_cast<int>(k), 0, 0};
      role_bounds(info.roles[k], var.min, var.max, mf.params[k], p.lower, p.upper);
      all_.push_back(p);
      base_value_.push_back(mf.params[k]);
    }
    // Lower-MF quantities exist only for type-2 systems with function-valued terms.
    if (base_.is_type2() && !fuzzy::is_sugeno_shape(mf.shape)) {
      all_.push_back({prefix + "scale", at, ParamKind::Scale, -1, kScaleMin, 1.0});
      base_value_.push_back(mf.scale);
      if (sel.split_lag) {
        all_.push_back({prefix + "lag_left", at, ParamKind::LagLeft, -1, 0.0, kLagMax});
        base_value_.push_back(mf.lag_left);
        all_.push_back({prefix + "lag_right", at, ParamKind::LagRight, -1, 0.0, kLagMax});
        base_value_.push_back(mf.lag_right);
      } else {
        all_.push_back({prefix + "lag", at, ParamKind::Lag, -1, 0.0, kLagMax});
        base_value_.push_back(0.5 * (mf.lag_left + mf.lag_right));
      }
    }
    slot.count = static_cast<int>(all_.size()) - slot.first;
    slots_.push_back(slot);
  }

  std::vector<char> used_only(sel.only.size(), 0), used_freeze(sel.freeze.size(), 0);
  position_.assign(all_.size(), -1);
  for (std::size_t i = 0; i < all_.size(); ++i) {
    const Parameter& p = all_[i];
    const bool is_upper = p.kind == ParamKind::Upper;
    const bool is_input = p.at.kind == VariableKind::Input;
    bool take = (is_upper ? sel.upper : sel.lower) && (is_input ? sel.inputs : sel.outputs);
    if (!sel.only.empty()) {
      bool m = false;
      for (std::size_t k = 0; k < sel.only.size(); ++k)
        if (glob_match(sel.only[k], p.name)) { m = true; used_only[k] = 1; }
      take = take && m;
    }
    for (std::size_t k = 0; k < sel.freeze.size(); ++k)
      if (glob_match(sel.freeze[k], p.name)) { used_freeze[k] = 1; take = false; }
    if (take) {
      position_[i] = static_cast<int>(free_.size());
      free_.push_back(static_cast<int>(i));
    }
  }
  for (std::size_t k = 0; k < sel.only.size(); ++k)
    if (!used_only[k])
      throw std::invalid_argument("tune: pattern '" + sel.only[k] + "' matches no parameter");
  for (std::size_t k = 0; k < sel.freeze.size(); ++k)
    if (!used_freeze[k])
      throw std::invalid_argument("freeze: pattern '" + sel.freeze[k] + "' matches no parameter");
  if (free_.empty())
    throw std::invalid_argument("nothing to tune: the selection leaves no free parameter");

  if (!(sel.radius >= 0.0 && sel.radius <= 1.0))
    throw std::invalid_argument("radius must be in [0, 1], got " + std::to_string(sel.radius));
  lower_.resize(dim());
  upper_.resize(dim());
  hard_lower_.resize(dim());
  hard_upper_.resize(dim());
  for (int k = 0; k < dim(); ++k) {
    const Parameter& p = all_[free_[k]];
    names_.push_back(p.name);
    hard_lower_[k] = lower_[k] = p.lower;
    hard_upper_[k] = upper_[k] = p.upper;
    if (sel.radius > 0.0) {
      const double c = clip(base_value_[free_[k]], p.lower, p.upper);
      const double r = sel.radius * (p.upper - p.lower);
      lower_[k] = std::max(p.lower, c - r);
      upper_[k] = std::min(p.upper, c + r);
    }
  }
}

void ParameterSpace::check_compatible(const fuzzy::FuzzySystem& sys) const {
  const auto mine = base_.mf_locations();
  const auto theirs = sys.mf_locations();
  if (mine.size() != theirs.size() || sys.num_inputs() != base_.num_inputs() ||
      sys.num_outputs() != base_.num_outputs())
    throw std::invalid_argument("controller has a different structure (variables or terms) than the "
                                "parameter space's base controller");
  for (std::size_t i = 0; i < mine.size(); ++i) {
    const auto& a = base_.mf(mine[i]);
    const auto& b = sys.mf(theirs[i]);
    const auto& va = base_.variable(mine[i].kind, mine[i].variable);
    const auto& vb = sys.variable(theirs[i].kind, theirs[i].variable);
    if (va.name != vb.name || va.terms[mine[i].term].name != vb.terms[theirs[i].term].name)
      throw std::invalid_argument(sys.describe(theirs[i]) + ": expected " + base_.describe(mine[i]));
    if (a.shape != b.shape || a.params.size() != b.params.size())
      throw std::invalid_argument(sys.describe(theirs[i]) + ": shape " + fuzzy::shape_name(b.shape) +
                                  " differs from the base's " + fuzzy::shape_name(a.shape));
  }
}

ParameterSpace::Vector ParameterSpace::encode(const fuzzy::FuzzySystem& sys) const {
  check_compatible(sys);
  Vector x(dim());
  for (int k = 0; k < dim(); ++k) {
    const Parameter& p = all_[free_[k]];
    const Membership& mf = sys.mf(p.at);
    switch (p.kind) {
      case ParamKind::Upper: x[k] = mf.params[p.index]; break;
      case ParamKind::Scale: x[k] = mf.scale; break;
      case ParamKind::Lag: x[k] = 0.5 * (mf.lag_left + mf.lag_right); break;
      case ParamKind::LagLeft: x[k] = mf.lag_left; break;
      case ParamKind::LagRight: x[k] = mf.lag_right; break;
    }
  }
  return x;
}

void ParameterSpace::build_mf(const MfSlot& s, const double* x, double* params, double& scale,
                              double& lag_l, double& lag_r) const {
  const Membership& b = base_.mf(s.at);
  scale = b.scale;
  lag_l = b.lag_left;
  lag_r = b.lag_right;
  const int np = static_cast<int>(b.params.size());
  for (int k = 0; k < np; ++k) params[k] = b.params[k];
  for (int i = s.first; i < s.first + s.count; ++i) {
    const Parameter& p = all_[i];
    const int pos = position_[i];
    const double v = pos >= 0 ? clip(x[pos], p.lower, p.upper) : base_value_[i];
    switch (p.kind) {
      case ParamKind::Upper: params[p.index] = v; break;
      case ParamKind::Scale: scale = v; break;
      case ParamKind::Lag: lag_l = lag_r = v; break;
      case ParamKind::LagLeft: lag_l = v; break;
      case ParamKind::LagRight: lag_r = v; break;
    }
  }
  // Repair by construction: feet in order, a triangle never of zero width.
  const std::size_t feet = fuzzy::shape_info(b.shape).ordered_feet;
  if (feet > 1) std::sort(params, params + feet);
  if (b.shape == Shape::Tri) {
    const fuzzy::Variable& var = base_.variable(s.at.kind, s.at.variable);
    const double min_width = 1e-3 * (var.max - var.min);
    if (params[2] - params[0] < min_width) {  // widen about the middle, inside the bounds
      const double lb = all_[s.first].lower, ub = all_[s.first + 2].upper;
      const double mid = std::min(std::max(0.5 * (params[0] + params[2]), lb + 0.5 * min_width),
                                  ub - 0.5 * min_width);
      params[0] = mid - 0.5 * min_width;
      params[2] = mid + 0.5 * min_width;
      params[1] = std::min(std::max(params[1], params[0]), params[2]);
    }
  }
  if (b.shape == Shape::GBell && params[0] == 0.0) params[0] = 1e-9;
  // Frozen base values may themselves be outside (0, 1] / [0, 1) only if the base was invalid,
  // which FuzzySystem never allows; clip anyway so decode cannot fail.
  scale = std::min(std::max(scale, 1e-12), 1.0);
  lag_l = std::min(std::max(lag_l, 0.0), kLagMax);
  lag_r = std::min(std::max(lag_r, 0.0), kLagMax);
  if (!base_.is_type2()) { scale = b.scale; lag_l = b.lag_left; lag_r = b.lag_right; }
}

void ParameterSpace::decode_into(const double* x, fuzzy::FuzzySystem& into) const {
  double params[8];
  double scale, lag_l, lag_r;
  for (const MfSlot& s : slots_) {
    bool any_free = false;
    for (int i = s.first; i < s.first + s.count; ++i) any_free = any_free || position_[i] >= 0;
    if (!any_free) continue;
    build_mf(s, x, params, scale, lag_l, lag_r);
    if (!into.is_type2()) {  // a type-1 system has no lower MF: only the upper one is decoded
      scale = 1.0;
      lag_l = lag_r = 0.0;
    }
    const Membership& b = base_.mf(s.at);
    into.set_mf(s.at, b.shape, params, b.params.size(), scale, lag_l, lag_r);
  }
}

fuzzy::FuzzySystem ParameterSpace::decode(const double* x) const {
  fuzzy::FuzzySystem sys = base_;
  decode_into(x, sys);
  return sys;
}

ParameterSpace::Vector ParameterSpace::repair(const double* x) const {
  return encode(decode(x));
}

}  // namespace iaofc::tuning
