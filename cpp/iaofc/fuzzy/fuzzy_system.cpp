#include "iaofc/fuzzy/fuzzy_system.hpp"

#include "iaofc/core/number_text.hpp"
#include "iaofc/fuzzy/aggregate.hpp"

#include <algorithm>

#include <Eigen/Core>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace iaofc::fuzzy {

namespace {
std::string fmt(double v) { return core::number_text(v, core::kRoundTripDigits); }
[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }

inline double probor(double a, double b) { return a + b - a * b; }
}  // namespace

const char* method_name(AndMethod m) { return m == AndMethod::Min ? "min" : "prod"; }
const char* method_name(OrMethod m) { return m == OrMethod::Max ? "max" : "probor"; }
const char* method_name(ImpMethod m) { return m == ImpMethod::Min ? "min" : "prod"; }
const char* method_name(AggMethod m) {
  return m == AggMethod::Max ? "max" : (m == AggMethod::Sum ? "sum" : "probor");
}
AndMethod parse_and_method(const std::string& s) {
  if (s == "min") return AndMethod::Min;
  if (s == "prod" || s == "algebraic_product") return AndMethod::Prod;
  fail("unknown AND method '" + s + "' (expected min or prod; Octave's algebraic_product = prod)");
}
OrMethod parse_or_method(const std::string& s) {
  if (s == "max") return OrMethod::Max;
  if (s == "probor" || s == "algebraic_sum") return OrMethod::ProbOr;
  fail("unknown OR method '" + s + "' (expected max or probor; Octave's algebraic_sum = probor)");
}
ImpMethod parse_imp_method(const std::string& s) {
  if (s == "min") return ImpMethod::Min;
  if (s == "prod" || s == "algebraic_product") return ImpMethod::Prod;
  fail("unknown implication method '" + s +
       "' (expected min or prod; Octave's algebraic_product = prod)");
}
AggMethod parse_agg_method(const std::string& s) {
  if (s == "max") return AggMethod::Max;
  if (s == "sum") return AggMethod::Sum;
  if (s == "probor" || s == "algebraic_sum") return AggMethod::ProbOr;
  fail("unknown aggregation method '" + s +
       "' (expected max, sum or probor; Octave's algebraic_sum = probor)");
}
const char* method_name(DefuzzMethod m) {
  switch (m) {
    case DefuzzMethod::Centroid: return "centroid";
    case DefuzzMethod::Bisector: return "bisector";
    case DefuzzMethod::MOM: return "mom";
    case DefuzzMethod::SOM: return "som";
    case DefuzzMethod::LOM: return "lom";
    case DefuzzMethod::WtAver: return "wtaver";
    case DefuzzMethod::WtSum: return "wtsum";
  }
  return "?";
}
DefuzzMethod parse_defuzz_method(const std::string& s) {
  for (DefuzzMethod m : {DefuzzMethod::Centroid, DefuzzMethod::Bisector, DefuzzMethod::MOM,
                         DefuzzMethod::SOM, DefuzzMethod::LOM, DefuzzMethod::WtAver, DefuzzMethod::WtSum})
    if (s == method_name(m)) return m;
  fail("unknown defuzzification method '" + s +
       "' (expected centroid, bisector, mom, som, lom for Mamdani; wtaver, wtsum for Sugeno)");
}

void FuzzySystem::set_defuzz_method(DefuzzMethod m) {
  const bool sugeno_method = m == DefuzzMethod::WtAver || m == DefuzzMethod::WtSum;
  const std::string name = method_name(m);
  if (type_ == SystemType::Mamdani && sugeno_method)
    fail("defuzzification method '" + name + "' is for Sugeno systems (Mamdani: centroid, bisector, "
         "mom, som, lom)");
  if (type_ == SystemType::Sugeno && !sugeno_method)
    fail("defuzzification method '" + name + "' is for Mamdani systems (Sugeno: wtaver, wtsum)");
  if (type2_ && m != DefuzzMethod::Centroid && m != DefuzzMethod::WtAver)
    fail("defuzzification method '" + name + "' is for type-1 systems only (a type-2 system " +
         (type_ == SystemType::Mamdani ? "defuzzifies by type reduction: centroid"
                                       : "takes wtaver") + ")");
  defuzz_ = m;
}

FuzzySystem::FuzzySystem(std::string name, SystemType type, bool type2)
    : type_(type), type2_(type2), ant_offset_(1, 0) {
  set_name(name);
  if (type == SystemType::Sugeno) defuzz_ = DefuzzMethod::WtAver;
}

// ---------------------------------------------------------------- building

namespace {
// A Sugeno output's range only gives the no-rule-fired value, so MATLAB's [0 0] is allowed
// there (allow_point).
void check_range(const std::string& what, double min, double max, bool allow_point = false) {
  if (!std::isfinite(min) || !std::isfinite(max) || !(min < max || (allow_point && min == max)))
    fail(what + ": range must be finite with min < max" + (allow_point ? " (or min == max)" : "") +
         ", got [" + fmt(min) + ", " + fmt(max) + "]");
  if (std::abs(min) > kMaxMagnitude || std::abs(max) > kMaxMagnitude)
    fail(what + ": range must be within [-1e150, 1e150], got [" + fmt(min) + ", " + fmt(max) + "]");
}
void check_name(const std::string& what, const std::string& name) {
  if (name.empty()) fail(what + ": name must not be empty");
  if (name.find('\'') != std::string::npos || name.find('\n') != std::string::npos)
    fail(what + " '" + name + "': name must not contain quotes or newlines");
}
}  // namespace

void FuzzySystem::set_name(const std::string& name) {
  check_name("system", name);
  name_ = name;
}

int FuzzySystem::add_input(const std::string& name, double min, double max) {
  check_name("input", name);
  if (find_input(name) >= 0) fail("input '" + name + "' already exists");
  check_range("input '" + name + "'", min, max);
  if (type_ == SystemType::Sugeno)
    for (const auto& o : outputs_)
      for (const auto& t : o.terms)
        if (t.mf.shape == Shape::Linear)
          fail("input '" + name + "': cannot add an input after linear output terms exist");
  inputs_.push_back(Variable{name, min, max, {}});
  for (auto& r : rules_) r.antecedents.push_back(0);
  compile_inputs();
  return static_cast<int>(inputs_.size()) - 1;
}

int FuzzySystem::add_output(const std::string& name, double min, double max) {
  check_name("output", name);
  if (find_output(name) >= 0) fail("output '" + name + "' already exists");
  check_range("output '" + name + "'", min, max, type_ == SystemType::Sugeno);
  outputs_.push_back(Variable{name, min, max, {}});
  for (auto& r : rules_) r.consequents.push_back(0);
  grids_.emplace_back();
  grids_pad_.emplace_back();
  samples_up_.emplace_back();
  samples_lo_.emplace_back();
  resample(static_cast<int>(outputs_.size()) - 1);
  return static_cast<int>(outputs_.size()) - 1;
}

const Variable& FuzzySystem::variable(VariableKind kind, int i) const {
  const auto& vs = kind == VariableKind::Input ? inputs_ : outputs_;
  if (i < 0 || i >= static_cast<int>(vs.size()))
    fail(std::string(kind == VariableKind::Input ? "input" : "output") + " index " +
         std::to_string(i) + " out of range (have " + std::to_string(vs.size()) + ")");
  return vs[i];
}

void FuzzySystem::check_mf_allowed(const std::string& where, VariableKind kind,
                                   const Membership& mf) const {
  mf.validate(where, inputs_.size());
  const bool sugeno_shape = is_sugeno_shape(mf.shape);
  if (kind == VariableKind::Output && type_ == SystemType::Sugeno && !sugeno_shape)
    fail(where + ": Sugeno outputs take 'constant' or 'linear' terms, got '" +
         shape_name(mf.shape) + "'");
  if (sugeno_shape && !(kind == VariableKind::Output && type_ == SystemType::Sugeno))
    fail(where + ": '" + shape_name(mf.shape) + "' is only allowed for Sugeno outputs");
  // A consequent is a point, not a set: a lower MF would be ignored (and not written to .fis).
  if (sugeno_shape && !mf.is_type1())
    fail(where + ": Sugeno consequents have no lower MF (scale 1, lag 0), got scale " + fmt(mf.scale) +
         ", lag [" + fmt(mf.lag_left) + " " + fmt(mf.lag_right) + "]");
  if (!type2_ && !mf.is_type1())
    fail(where + ": a type-1 system needs scale 1 and lag 0, got scale " + fmt(mf.scale) +
         ", lag [" + fmt(mf.lag_left) + " " + fmt(mf.lag_right) + "]");
}

int FuzzySystem::add_term(VariableKind kind, int variable_index, const std::string& name,
                          const Membership& mf, bool allow_duplicate_name) {
  const Variable& v = variable(kind, variable_index);
  const std::string where =
      std::string(kind == VariableKind::Input ? "input '" : "output '") + v.name + "', MF '" + name + "'";
  check_name(where, name);
  if (!allow_duplicate_name && v.find_term(name) >= 0)
    fail(where + ": a term with this name already exists");
  check_mf_allowed(where, kind, mf);
  // Only the new term is compiled or sampled, so building a system term by term is linear.
  if (kind == VariableKind::Input) {
    inputs_[variable_index].terms.push_back(Term{name, mf});
    if (variable_index + 1 == static_cast<int>(inputs_.size())) {
      compiled_terms_.emplace_back();  // the last input's terms end the flat array
      compile_term(variable_index, static_cast<int>(v.terms.size()) - 1);
    } else {
      compile_inputs();
    }
    if (!rules_.empty()) compile_rules();  // term indices (and the padding slots) moved
  } else {
    outputs_[variable_index].terms.push_back(Term{name, mf});
    const std::size_t curves = 2 * v.terms.size(), stride = this->stride();
    max_curves_ = std::max(max_curves_, curves);
    samples_up_[variable_index].resize(curves * stride, 0.0);
    samples_lo_[variable_index].resize(curves * stride, 0.0);
    sample_term(variable_index, static_cast<int>(v.terms.size()) - 1);
  }
  return static_cast<int>(v.terms.size()) - 1;
}

void FuzzySystem::validate_rule(const Rule& r, std::size_t index) const {
  const std::string where = "rule " + std::to_string(index + 1);
  if (r.antecedents.size() != inputs_.size())
    fail(where + ": needs " + std::to_string(inputs_.size()) + " antecedents (one per input), got " +
         std::to_string(r.antecedents.size()));
  if (r.consequents.size() != outputs_.size())
    fail(where + ": needs " + std::to_string(outputs_.size()) +
         " consequents (one per output), got " + std::to_string(r.consequents.size()));
  for (std::size_t i = 0; i < inputs_.size(); ++i) {
    const int a = r.antecedents[i], n = static_cast<int>(inputs_[i].terms.size());
    if (a < -n || a > n)
      fail(where + ": input '" + inputs_[i].name + "' has " + std::to_string(n) +
           " MFs, got index " + std::to_string(a));
  }
  for (std::size_t o = 0; o < outputs_.size(); ++o) {
    const int c = r.consequents[o], n = static_cast<int>(outputs_[o].terms.size());
    if (c < -n || c > n)
      fail(where + ": output '" + outputs_[o].name + "' has " + std::to_string(n) +
           " MFs, got index " + std::to_string(c));
    if (c < 0 && type_ == SystemType::Sugeno)
      fail(where + ": output '" + outputs_[o].name + "': Sugeno consequents cannot be negated");
  }
  if (!(r.weight >= 0.0 && r.weight <= 1.0))
    fail(where + ": weight must be in [0, 1], got " + fmt(r.weight));
  if (r.connective != Connective::And && r.connective != Connective::Or)
    fail(where + ": connective must be 1 (AND) or 2 (OR)");
}

void FuzzySystem::add_rule(const Rule& rule) {
  validate_rule(rule, rules_.size());
  rules_.push_back(rule);
  compile_rule(rules_.size() - 1);  // appends: adding n rules is linear
}

void FuzzySystem::set_rules(const std::vector<Rule>& rules) {
  for (std::size_t i = 0; i < rules.size(); ++i) validate_rule(rules[i], i);
  rules_ = rules;
  compile_rules();
}

void FuzzySystem::clear_rules() {
  rules_.clear();
  compile_rules();
}

void FuzzySystem::compile_term(int i, int t) {
  const Membership& m = inputs_[i].terms[t].mf;
  CompiledTerm& c = compiled_terms_[input_offset_[i] + t];
  c.shape = m.shape;
  std::fill(c.p, c.p + 4, 0.0);
  std::copy(m.params.begin(), m.params.begin() + std::min<std::size_t>(4, m.params.size()), c.p);
  c.scale = m.scale;
  c.lag_left = type2_ ? m.lag_left : 0.0;
  c.lag_right = type2_ ? m.lag_right : 0.0;
  c.core_left = m.core_left();
  c.core_right = m.core_right();
  c.inv_left = 1.0 / (1.0 - c.lag_left);
  c.inv_right = 1.0 / (1.0 - c.lag_right);
}

void FuzzySystem::compile_inputs() {
  input_offset_.assign(inputs_.size(), 0);
  int off = 0;
  for (std::size_t i = 0; i < inputs_.size(); ++i) {
    input_offset_[i] = off;
    off += static_cast<int>(inputs_[i].terms.size());
  }
  compiled_terms_.resize(off);
  for (std::size_t i = 0; i < inputs_.size(); ++i)
    for (std::size_t t = 0; t < inputs_[i].terms.size(); ++t) compile_term(int(i), int(t));
}

void FuzzySystem::compile_rules() {
  ant_term_.clear();
  ant_offset_.assign(1, 0);
  ant_slot_.clear();
  slot_width_ = 1;  // at least one slot, so rules without antecedents read their pad
  for (const Rule& r : rules_) append_antecedents(r);
  for (std::size_t r = 0; r < rules_.size(); ++r)
    slot_width_ = std::max(slot_width_, ant_offset_[r + 1] - ant_offset_[r]);
  for (std::size_t r = 0; r < rules_.size(); ++r) append_slots(r);
}

// Rule r (the last one) appended to the compiled form; rows are rebuilt only when it is
// wider than every rule before it (at most once per input).
void FuzzySystem::compile_rule(std::size_t r) {
  append_antecedents(rules_[r]);
  if (ant_offset_[r + 1] - ant_offset_[r] > slot_width_) {
    compile_rules();
    return;
  }
  append_slots(r);
}

void FuzzySystem::append_antecedents(const Rule& r) {
  for (std::size_t i = 0; i < r.antecedents.size(); ++i) {
    const int a = r.antecedents[i];
    if (a == 0) continue;
    const int k = input_offset_[i] + (a > 0 ? a : -a) - 1;
    ant_term_.push_back(a > 0 ? k : ~k);
  }
  ant_offset_.push_back(static_cast<int>(ant_term_.size()));
}

void FuzzySystem::append_slots(std::size_t r) {
  const int T = static_cast<int>(compiled_terms_.size());
  const int b = ant_offset_[r], e = ant_offset_[r + 1];
  // Pad with 1 for AND, 0 for OR. A rule whose antecedents are all "don't care" is then
  // the empty minimum 1 (AND: fires at its weight) or the empty maximum 0 (OR: never), as
  // in MathWorks' evaluator (fis.c reads a don't-care as 1 under AND, 0 under OR).
  const int pad = rules_[r].connective != Connective::And ? 2 * T + 1 : 2 * T;
  for (int q = 0; q < slot_width_; ++q) {
    if (b + q >= e) {
      ant_slot_.push_back(pad);
      continue;
    }
    const int k = ant_term_[b + q];
    ant_slot_.push_back(k >= 0 ? k : T + ~k);
  }
}

void FuzzySystem::set_num_points(int n) {
  if (n < 2 || n > kMaxNumPoints)
    fail("number of output sample points must be in [2, " + std::to_string(kMaxNumPoints) + "], got " +
         std::to_string(n));
  num_points_ = n;
  for (std::size_t o = 0; o < outputs_.size(); ++o) resample(static_cast<int>(o));
}

void FuzzySystem::set_range(VariableKind kind, int i, double min, double max) {
  const Variable& v = variable(kind, i);
  check_range(std::string(kind == VariableKind::Input ? "input '" : "output '") + v.name + "'",
              min, max, kind == VariableKind::Output && type_ == SystemType::Sugeno);
  auto& vs = kind == VariableKind::Input ? inputs_ : outputs_;
  vs[i].min = min;
  vs[i].max = max;
  if (kind == VariableKind::Output) resample(i);
}

int FuzzySystem::find_input(const std::string& name) const {
  for (std::size_t i = 0; i < inputs_.size(); ++i)
    if (inputs_[i].name == name) return static_cast<int>(i);
  return -1;
}
int FuzzySystem::find_output(const std::string& name) const {
  for (std::size_t i = 0; i < outputs_.size(); ++i)
    if (outputs_[i].name == name) return static_cast<int>(i);
  return -1;
}

// Each output term is cached twice on the grid: as itself and negated (NOT t has
// upper 1 - LMF and lower 1 - UMF). Writes in place when sizes are unchanged.
void FuzzySystem::resample(int o) {
  const Variable& v = outputs_[o];
  const std::size_t n = static_cast<std::size_t>(num_points_), stride = this->stride();
  auto& grid = grids_[o];
  grid.resize(n);
  for (std::size_t j = 0; j < n; ++j)
    grid[j] = j + 1 == n ? v.max : v.min + (v.max - v.min) * static_cast<double>(j) / (n - 1);
  grids_pad_[o].assign(stride, 0.0);  // zero-padded copy for the blocked sums
  std::copy(grid.begin(), grid.end(), grids_pad_[o].begin());
  const std::size_t curves = 2 * v.terms.size();
  max_curves_ = std::max(max_curves_, curves);
  samples_up_[o].assign(curves * stride, 0.0);  // same size as before: no reallocation
  samples_lo_[o].assign(curves * stride, 0.0);
  for (std::size_t t = 0; t < v.terms.size(); ++t) sample_term(o, static_cast<int>(t));
}

// Term t of output o on the grid (and negated); the padding stays 0. Sugeno: nothing.
void FuzzySystem::sample_term(int o, int t) {
  if (type_ == SystemType::Sugeno) return;
  const std::size_t n = static_cast<std::size_t>(num_points_), stride = this->stride();
  const auto& grid = grids_[o];
  const Membership& mf = outputs_[o].terms[t].mf;
  double* u = samples_up_[o].data() + 2 * static_cast<std::size_t>(t) * stride;
  double* l = samples_lo_[o].data() + 2 * static_cast<std::size_t>(t) * stride;
  double* nu = u + stride;
  double* nl = l + stride;
  for (std::size_t j = 0; j < n; ++j) {
    const double uu = mf.upper(grid[j]);
    const double ll = mf.lower_from_upper(grid[j], uu);
    u[j] = uu;
    l[j] = ll;
    nu[j] = 1.0 - ll;
    nl[j] = 1.0 - uu;
  }
}

const double* FuzzySystem::sampled_upper(int o, int t) const {
  return samples_up_.at(o).data() + 2 * static_cast<std::size_t>(t) * stride();
}
const double* FuzzySystem::sampled_lower(int o, int t) const {
  return samples_lo_.at(o).data() + 2 * static_cast<std::size_t>(t) * stride();
}


// ---------------------------------------------------------------- parameters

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

// ---------------------------------------------------------------- evaluation

Workspace FuzzySystem::make_workspace() const {
  Workspace ws;
  std::size_t terms = 0;
  for (const auto& v : inputs_) terms += v.terms.size();
  ws.num_points_ = static_cast<std::size_t>(num_points_);
  ws.mu_lo_.assign(terms, 0.0);
  ws.mu_up_.assign(terms, 0.0);
  ws.ext_lo_.assign(2 * terms + 2, 0.0);
  ws.ext_up_.assign(2 * terms + 2, 0.0);
  ws.exp_arg_.assign(terms, 0.0);
  ws.fire_lo_.assign(rules_.size(), 0.0);
  ws.fire_up_.assign(rules_.size(), 0.0);
  std::size_t curves = 0;
  for (const auto& v : outputs_) curves = std::max(curves, 2 * v.terms.size());
  ws.group_lo_.assign(curves, 0.0);
  ws.group_up_.assign(curves, 0.0);
  ws.stride_ = stride();
  ws.agg_lo_.assign(outputs_.size() * ws.stride_, 0.0);
  ws.agg_up_.assign(outputs_.size() * ws.stride_, 0.0);
  ws.block_sums_.assign(4 * (ws.stride_ / kBlock), 0.0);
  const std::size_t items = std::max(rules_.size(), curves);
  ws.item_curve_.assign(items, 0);
  ws.item_lo_.assign(items, 0.0);
  ws.item_up_.assign(items, 0.0);
  ws.pt_x_.assign(rules_.size(), 0.0);
  ws.pt_lo_.assign(rules_.size(), 0.0);
  ws.pt_up_.assign(rules_.size(), 0.0);
  ws.intervals_.assign(outputs_.size(), Interval{0.0, 0.0});
  ws.no_fire_.assign(outputs_.size(), 0);
  return ws;
}

bool FuzzySystem::fits(const Workspace& ws) const {
  return ws.fire_lo_.size() == rules_.size() && ws.intervals_.size() == outputs_.size() &&
         ws.num_points_ == static_cast<std::size_t>(num_points_) &&
         ws.mu_lo_.size() == compiled_terms_.size() && ws.group_lo_.size() >= max_curves_;
}

void FuzzySystem::check_workspace(const Workspace& ws) const {
  if (!fits(ws))
    fail("workspace does not match this system (it changed shape); call make_workspace() again");
}

void FuzzySystem::check_inputs(const double* x) const {
  for (std::size_t i = 0; i < inputs_.size(); ++i)
    if (!std::isfinite(x[i]))
      fail("input '" + inputs_[i].name + "' must be finite, got " + fmt(x[i]));
}

double FuzzySystem::evaluate(const double* x, Workspace& ws) const {
  run(x, ws, tr_);
  return ws.intervals_.empty() ? 0.0 : ws.intervals_[0].mid();
}

void FuzzySystem::evaluate(const double* x, double* y, Workspace& ws) const {
  evaluate(x, y, ws, tr_);
}

void FuzzySystem::evaluate(const double* x, double* y, Workspace& ws, TypeReduction method) const {
  run(x, ws, method);
  for (std::size_t o = 0; o < outputs_.size(); ++o) y[o] = ws.intervals_[o].mid();
}

Interval FuzzySystem::evaluate_interval(const double* x, Workspace& ws) const {
  run(x, ws, tr_);
  return ws.intervals_.empty() ? Interval{0.0, 0.0} : ws.intervals_[0];
}

void FuzzySystem::evaluate_interval(const double* x, Interval* y, Workspace& ws,
                                    TypeReduction method) const {
  run(x, ws, method);
  for (std::size_t o = 0; o < outputs_.size(); ++o) y[o] = ws.intervals_[o];
}

void FuzzySystem::run(const double* x, Workspace& ws, TypeReduction method) const {
  check_workspace(ws);
  // 1. Fuzzify: [LMF, UMF] of every input term.
  // gaussmf and sigmf (nearly every term) take their exp in a separate tight loop, so the
  // calls overlap instead of each waiting for its argument; same expressions as the shapes.
  double* ea = ws.exp_arg_.data();
  for (std::size_t i = 0; i < inputs_.size(); ++i) {
    const double xi = x[i];
    const int begin = input_offset_[i];
    const int end = begin + static_cast<int>(inputs_[i].terms.size());
    for (int k = begin; k < end; ++k) {
      const CompiledTerm& c = compiled_terms_[k];
      if (c.shape == Shape::Gauss) {
        const double d = (xi - c.p[1]) / c.p[0];
        ea[k] = -0.5 * d * d;
      } else if (c.shape == Shape::Sig) {
        ea[k] = -c.p[0] * (xi - c.p[1]);
      }
    }
  }
  for (std::size_t k = 0; k < compiled_terms_.size(); ++k) {
    const Shape sh = compiled_terms_[k].shape;
    if (sh == Shape::Gauss || sh == Shape::Sig) ea[k] = std::exp(ea[k]);
  }
  for (std::size_t i = 0; i < inputs_.size(); ++i) {
    const double xi = x[i];
    const int begin = input_offset_[i];
    const int end = begin + static_cast<int>(inputs_[i].terms.size());
    for (int k = begin; k < end; ++k) {
      const CompiledTerm& c = compiled_terms_[k];
      const double u = c.shape == Shape::Gauss ? ea[k]
                       : c.shape == Shape::Sig ? 1.0 / (1.0 + ea[k])
                                               : upper_membership(c.shape, c.p, xi);
      const bool right = xi > c.core_right && !(xi < c.core_left);
      const double v = right ? (u - c.lag_right) * c.inv_right : (u - c.lag_left) * c.inv_left;
      ws.mu_up_[k] = u;
      ws.mu_lo_[k] = v > 0.0 ? c.scale * v : 0.0;
    }
  }
  // 2-3. Firing intervals, operator applied to the lower and upper ends separately.
  const bool and_min = and_ == AndMethod::Min, or_max = or_ == OrMethod::Max;
  const double* mlo = ws.mu_lo_.data();
  const double* mup = ws.mu_up_.data();
  if (and_min && or_max) {
    // Fixed-width rows over [terms, NOT terms, 1, 0]: no per-antecedent branches.
    const std::size_t T = compiled_terms_.size();
    double* el = ws.ext_lo_.data();
    double* eu = ws.ext_up_.data();
    for (std::size_t k = 0; k < T; ++k) {
      el[k] = mlo[k];
      eu[k] = mup[k];
      el[T + k] = 1.0 - mup[k];
      eu[T + k] = 1.0 - mlo[k];
    }
    el[2 * T] = eu[2 * T] = 1.0;
    el[2 * T + 1] = eu[2 * T + 1] = 0.0;
    const int W = slot_width_;
    const int* slot = ant_slot_.data();
    for (std::size_t r = 0; r < rules_.size(); ++r, slot += W) {
      double fl = el[slot[0]], fu = eu[slot[0]];
      if (rules_[r].connective == Connective::And) {
        for (int q = 1; q < W; ++q) { fl = std::min(fl, el[slot[q]]); fu = std::min(fu, eu[slot[q]]); }
      } else {
        for (int q = 1; q < W; ++q) { fl = std::max(fl, el[slot[q]]); fu = std::max(fu, eu[slot[q]]); }
      }
      const double w = rules_[r].weight;
      ws.fire_lo_[r] = fl * w;
      ws.fire_up_[r] = fu * w;
    }
  } else
  for (std::size_t r = 0; r < rules_.size(); ++r) {
    const int b = ant_offset_[r], e = ant_offset_[r + 1];
    const bool is_and = rules_[r].connective == Connective::And;
    double fl = is_and ? 1.0 : 0.0, fu = fl;
    for (int q = b; q < e; ++q) {
      const int k = ant_term_[q];
      double l, u;
      if (k >= 0) {
        l = mlo[k];
        u = mup[k];
      } else {
        l = 1.0 - mup[~k];
        u = 1.0 - mlo[~k];
      }
      if (is_and) {
        if (and_min) { fl = std::min(fl, l); fu = std::min(fu, u); }
        else { fl *= l; fu *= u; }
      } else {
        if (or_max) { fl = std::max(fl, l); fu = std::max(fu, u); }
        else { fl = probor(fl, l); fu = probor(fu, u); }
      }
    }
    const double w = rules_[r].weight;
    ws.fire_lo_[r] = fl * w;
    ws.fire_up_[r] = fu * w;
  }
  // 4-8. Per output.
  for (std::size_t o = 0; o < outputs_.size(); ++o) {
    if (type_ == SystemType::Mamdani)
      run_mamdani_output(static_cast<int>(o), ws, method);
    else
      run_sugeno_output(static_cast<int>(o), x, ws, method);
  }
}

namespace {
// Rounding can put y_l one step above y_r (seen: 8.9e-16) or a Mamdani result a few ulps
// outside a tiny output range; the exact values satisfy lo <= y_l <= y_r <= hi.
Interval settle(Interval iv, double lo, double hi, bool clamp) {
  if (iv.lower > iv.upper) iv.lower = iv.upper = 0.5 * (iv.lower + iv.upper);
  if (clamp) {
    iv.lower = std::min(std::max(iv.lower, lo), hi);
    iv.upper = std::min(std::max(iv.upper, lo), hi);
  }
  return iv;
}

// MATLAB's type-1 defuzzification of the aggregate mu on the grid (fis.c's definitions):
// bisector = first grid point where the running sum reaches half the total; mom = the mean
// of the maximising grid indices; som / lom = the maximising point smallest / largest in
// magnitude (the first one on ties). Needs some mu > 0.
double defuzz_type1(DefuzzMethod m, const double* y, const double* mu, std::size_t n, double lo,
                    double hi) {
  if (m == DefuzzMethod::Bisector) {
    double total = 0.0;
    for (std::size_t j = 0; j < n; ++j) total += mu[j];
    double part = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      part += mu[j];
      if (part >= total / 2) return y[j];
    }
    return y[n - 1];
  }
  double top = 0.0;
  for (std::size_t j = 0; j < n; ++j) top = std::max(top, mu[j]);
  if (m == DefuzzMethod::MOM) {
    double sum = 0.0, count = 0.0;
    for (std::size_t j = 0; j < n; ++j)
      if (mu[j] == top) { sum += static_cast<double>(j); count += 1.0; }
    return lo + (hi - lo) * (sum / count) / static_cast<double>(n - 1);
  }
  std::size_t best = 0;
  bool found = false;
  for (std::size_t j = 0; j < n; ++j) {
    if (mu[j] != top) continue;
    const double d = std::abs(y[j]), b = std::abs(y[best]);
    if (!found || (m == DefuzzMethod::SOM ? d < b : d > b)) best = j;
    found = true;
  }
  return y[best];
}
}  // namespace

void FuzzySystem::run_mamdani_output(int o, Workspace& ws, TypeReduction method) const {
  const std::size_t n = static_cast<std::size_t>(num_points_), stride = ws.stride_;
  const std::size_t curves = 2 * outputs_[o].terms.size();
  double* AL = ws.agg_lo_.data() + o * stride;
  double* AU = ws.agg_up_.data() + o * stride;
  const double* SU = samples_up_[o].data();
  const double* SL = samples_lo_[o].data();
  int* item = ws.item_curve_.data();
  double* ilo = ws.item_lo_.data();
  double* iup = ws.item_up_.data();
  std::size_t items = 0;

  // max_r imp(f_r, m(y)) = imp(max_r f_r, m(y)) for min and prod, and the same holds for
  // sum with prod: combine the firing of rules sharing a consequent first, then clip
  // each distinct curve once. Otherwise every fired rule is its own item.
  const bool imp_min = imp_ == ImpMethod::Min;
  const bool grouped = agg_ == AggMethod::Max || (agg_ == AggMethod::Sum && !imp_min);
  if (grouped) {
    double* gl = ws.group_lo_.data();
    double* gu = ws.group_up_.data();
    std::fill(gl, gl + curves, 0.0);
    std::fill(gu, gu + curves, 0.0);
    for (std::size_t r = 0; r < rules_.size(); ++r) {
      const int c = rules_[r].consequents[o];
      if (c == 0) continue;
      const int k = curve_index(c);
      if (agg_ == AggMethod::Max) {
        gl[k] = std::max(gl[k], ws.fire_lo_[r]);
        gu[k] = std::max(gu[k], ws.fire_up_[r]);
      } else {
        gl[k] += ws.fire_lo_[r];
        gu[k] += ws.fire_up_[r];
      }
    }
    for (std::size_t k = 0; k < curves; ++k)
      if (gu[k] > 0.0) {  // fl <= fu, so a curve with fu = 0 contributes nothing
        item[items] = static_cast<int>(k);
        ilo[items] = gl[k];
        iup[items] = gu[k];
        ++items;
      }
  } else {
    for (std::size_t r = 0; r < rules_.size(); ++r) {
      const int c = rules_[r].consequents[o];
      if (c == 0 || !(ws.fire_up_[r] > 0.0)) continue;
      item[items] = curve_index(c);
      ilo[items] = ws.fire_lo_[r];
      iup[items] = ws.fire_up_[r];
      ++items;
    }
  }
  using Block = Eigen::Array<double, static_cast<int>(kBlock), 1>;
  // imp returns an expression; agg folds it into the accumulator in place.
  auto vmin = [](double f, const auto& s) { return s.min(f); };
  auto vmul = [](double f, const auto& s) { return s * f; };
  auto vmax = [](Block& a, const auto& b) { a = a.max(b); };
  auto vsum = [](Block& a, const auto& b) { a += b; };
  auto vprobor = [](Block& a, const auto& b) { a = a + b - a * b; };
  const double* Y = grids_pad_[o].data();
  double* BS = ws.block_sums_.data();
  auto aggregate = [&](auto imp, auto agg) {
    return detail::aggregate_blocks<kBlock>(stride, items, item, ilo, iup, SL, SU, Y, AL, AU, BS, imp, agg);
  };
  Sums sums;
  if (agg_ == AggMethod::Max && imp_min && detail::aggregate_max_min_available()) {
    // The default operators: hand-vectorised kernel (AVX2 when the CPU has it).
    detail::aggregate_max_min({stride, items, item, ilo, iup, SL, SU, Y, AL, AU, BS});
    for (std::size_t b = 0; b < stride / kBlock; ++b) {
      sums.xl += BS[4 * b];
      sums.l += BS[4 * b + 1];
      sums.xu += BS[4 * b + 2];
      sums.u += BS[4 * b + 3];
    }
  } else if (agg_ == AggMethod::Max) {
    if (imp_min) sums = aggregate(vmin, vmax);
    else sums = aggregate(vmul, vmax);
  } else if (agg_ == AggMethod::Sum) {
    if (imp_min) sums = aggregate(vmin, vsum);
    else sums = aggregate(vmul, vsum);
  } else {
    if (imp_min) sums = aggregate(vmin, vprobor);
    else sums = aggregate(vmul, vprobor);
  }

  const double* grid = grids_[o].data();
  const double omin = outputs_[o].min, omax = outputs_[o].max;
  const double middle = 0.5 * (omin + omax);
  if (!type2_) {
    // Type-1: the discrete centroid of the aggregated set (or MATLAB's other methods).
    const bool none = !(sums.u > 0.0);
    ws.no_fire_[o] = none;
    const double y = none ? middle
                     : defuzz_ == DefuzzMethod::Centroid ? sums.xu / sums.u
                                                         : defuzz_type1(defuzz_, grid, AU, n, omin, omax);
    ws.intervals_[o] = settle({y, y}, omin, omax, true);
    return;
  }
  if (method == TypeReduction::KarnikMendel && sums.l > 0.0) {
    // KM's fixed point found directly from the block totals (same switch point, no iteration;
    // the generic reducer still serves every other method and the no-lower-weight case).
    ws.no_fire_[o] = 0;
    ws.intervals_[o] =
        settle(reduce_karnik_mendel_blocks(grid, AL, AU, n, BS, stride / kBlock, kBlock, sums), omin, omax, true);
    return;
  }
  const Reduction red = type_reduce(method, grid, AL, AU, n, sums);
  ws.no_fire_[o] = red.empty;
  ws.intervals_[o] = red.empty ? Interval{middle, middle} : settle(red.y, omin, omax, true);
}

void FuzzySystem::run_sugeno_output(int o, const double* x, Workspace& ws,
                                    TypeReduction method) const {
  const auto& terms = outputs_[o].terms;
  std::size_t m = 0;
  for (std::size_t r = 0; r < rules_.size(); ++r) {
    const int c = rules_[r].consequents[o];
    if (c <= 0 || !(ws.fire_up_[r] > 0.0)) continue;
    const Membership& mf = terms[c - 1].mf;
    double z;
    if (mf.shape == Shape::Constant) {
      z = mf.params[0];
    } else {
      z = mf.params[inputs_.size()];
      for (std::size_t i = 0; i < inputs_.size(); ++i) z += mf.params[i] * x[i];
    }
    ws.pt_x_[m] = z;
    ws.pt_lo_[m] = ws.fire_lo_[r];
    ws.pt_up_[m] = ws.fire_up_[r];
    ++m;
  }
  const double middle = 0.5 * (outputs_[o].min + outputs_[o].max);
  if (m == 0) {
    ws.no_fire_[o] = 1;
    ws.intervals_[o] = {middle, middle};
    return;
  }
  ws.no_fire_[o] = 0;
  if (!type2_) {
    double a = 0.0, b = 0.0;
    for (std::size_t k = 0; k < m; ++k) { a += ws.pt_x_[k] * ws.pt_up_[k]; b += ws.pt_up_[k]; }
    const double y = defuzz_ == DefuzzMethod::WtSum ? a : a / b;  // MATLAB's wtsum / wtaver
    ws.intervals_[o] = {y, y};
    return;
  }
  // Insertion sort of the (few) rule outputs with their weights, in place.
  double* px = ws.pt_x_.data();
  double* pl = ws.pt_lo_.data();
  double* pu = ws.pt_up_.data();
  for (std::size_t k = 1; k < m; ++k) {
    const double vx = px[k], vl = pl[k], vu = pu[k];
    std::size_t j = k;
    for (; j > 0 && px[j - 1] > vx; --j) {
      px[j] = px[j - 1];
      pl[j] = pl[j - 1];
      pu[j] = pu[j - 1];
    }
    px[j] = vx;
    pl[j] = vl;
    pu[j] = vu;
  }
  const Reduction red = type_reduce(method, ws.pt_x_.data(), ws.pt_lo_.data(), ws.pt_up_.data(), m);
  // A Sugeno output may leave its range (linear consequents): order the ends, no clamp.
  ws.intervals_[o] = red.empty ? Interval{middle, middle} : settle(red.y, 0.0, 0.0, false);
  ws.no_fire_[o] = red.empty;
}

// ---------------------------------------------------------------- conversions

FuzzySystem FuzzySystem::to_type1() const {
  FuzzySystem t = *this;
  t.type2_ = false;
  for (auto* vs : {&t.inputs_, &t.outputs_})
    for (auto& v : *vs)
      for (auto& term : v.terms) {
        term.mf.scale = 1.0;
        term.mf.lag_left = 0.0;
        term.mf.lag_right = 0.0;
      }
  for (std::size_t o = 0; o < t.outputs_.size(); ++o) t.resample(static_cast<int>(o));
  t.compile_inputs();
  return t;
}

void FuzzySystem::validate() const {
  for (std::size_t i = 0; i < inputs_.size(); ++i)
    for (std::size_t t = 0; t < inputs_[i].terms.size(); ++t)
      check_mf_allowed(describe({VariableKind::Input, int(i), int(t)}), VariableKind::Input,
                       inputs_[i].terms[t].mf);
  for (std::size_t o = 0; o < outputs_.size(); ++o)
    for (std::size_t t = 0; t < outputs_[o].terms.size(); ++t)
      check_mf_allowed(describe({VariableKind::Output, int(o), int(t)}), VariableKind::Output,
                       outputs_[o].terms[t].mf);
  for (std::size_t r = 0; r < rules_.size(); ++r) validate_rule(rules_[r], r);
}

}  // namespace iaofc::fuzzy
