// FuzzySystem: access to every MF by location, for tuning (read, replace in place).
#include <stdexcept>
#include <string>

#include "iaofc/fuzzy/fuzzy_system.hpp"

namespace iaofc::fuzzy {

namespace {
[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }
}  // namespace

std::vector<MfLocation> FuzzySystem::mf_locations() const {
  std::vector<MfLocation> out;
  for (std::size_t i = 0; i < inputs_.size(); ++i)
    for (std::size_t t = 0; t < inputs_[i].terms.size(); ++t)
      out.push_back({VariableKind::Input, static_cast<int>(i), static_cast<int>(t)});
  for (std::size_t o = 0; o < outputs_.size(); ++o)
    for (std::size_t t = 0; t < outputs_[o].terms.size(); ++t)
      out.push_back({VariableKind::Output, static_cast<int>(o), static_cast<int>(t)});
  return out;
}

const Membership& FuzzySystem::mf(const MfLocation& at) const {
  const Variable& v = variable(at.kind, at.variable);
  if (at.term < 0 || at.term >= static_cast<int>(v.terms.size()))
    fail(describe(at) + ": MF index out of range");
  return v.terms[at.term].mf;
}

std::string FuzzySystem::describe(const MfLocation& at) const {
  const Variable& v = variable(at.kind, at.variable);
  std::string s = std::string(at.kind == VariableKind::Input ? "input '" : "output '") + v.name + "'";
  if (at.term >= 0 && at.term < static_cast<int>(v.terms.size()))
    s += ", MF '" + v.terms[at.term].name + "'";
  else
    s += ", MF #" + std::to_string(at.term + 1);
  return s;
}

void FuzzySystem::set_mf(const MfLocation& at, const Membership& m) {
  set_mf(at, m.shape, m.params.data(), m.params.size(), m.scale, m.lag_left, m.lag_right);
}

void FuzzySystem::set_mf(const MfLocation& at, Shape shape, const double* params,
                         std::size_t n_params, double scale, double lag_left, double lag_right) {
  (void)mf(at);  // range check
  // Messages (which allocate) are only built on failure: a valid call allocates nothing.
  auto check = [&](const Membership& m) {
    try {
      check_mf_allowed(std::string(), at.kind, m);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(describe(at) + e.what());
    }
  };
  auto& vs = at.kind == VariableKind::Input ? inputs_ : outputs_;
  Membership& target = vs[at.variable].terms[at.term].mf;
  const std::size_t want = shape_param_count(shape, inputs_.size());
  if (n_params != want)
    fail(describe(at) + ": " + shape_name(shape) + " takes " + std::to_string(want) +
         " parameters, got " + std::to_string(n_params));
  const Shape old_shape = target.shape;
  const double old_scale = target.scale, old_ll = target.lag_left, old_lr = target.lag_right;
  // Swap the new values in, validate, roll back on failure (no allocation if same count).
  double old_params[16];
  const bool small = target.params.size() <= 16 && target.params.size() == n_params;
  if (small) {
    std::copy(target.params.begin(), target.params.end(), old_params);
    std::copy(params, params + n_params, target.params.begin());
    target.shape = shape;
    target.scale = scale;
    target.lag_left = lag_left;
    target.lag_right = lag_right;
    try {
      check(target);
    } catch (...) {
      std::copy(old_params, old_params + n_params, target.params.begin());
      target.shape = old_shape;
      target.scale = old_scale;
      target.lag_left = old_ll;
      target.lag_right = old_lr;
      throw;
    }
  } else {
    Membership cand(shape, std::vector<double>(params, params + n_params), scale, lag_left, lag_right);
    check(cand);
    target = std::move(cand);
  }
  if (at.kind == VariableKind::Output)
    sample_term(at.variable, at.term);  // the grid and the other terms are unchanged
  else
    compile_term(at.variable, at.term);
}

}  // namespace iaofc::fuzzy
