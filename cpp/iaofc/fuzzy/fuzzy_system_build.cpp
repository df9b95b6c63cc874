// FuzzySystem: building and validation (variables, terms, rules, methods, ranges), the
// compiled form of the inputs and rules for the hot loop, and the output MFs sampled on the
// grid.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "iaofc/core/number_text.hpp"
#include "iaofc/fuzzy/fuzzy_system.hpp"

namespace iaofc::fuzzy {

namespace {
std::string fmt(double v) { return core::number_text(v, core::kRoundTripDigits); }
[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }
}  // namespace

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
  update_paths();
}

void FuzzySystem::update_paths() {
  min_max_ = and_ == AndMethod::Min && or_ == OrMethod::Max;
  group_in_firing_ = min_max_ && type_ == SystemType::Mamdani && agg_ == AggMethod::Max;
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
  used_curves_.emplace_back();
  resample(static_cast<int>(outputs_.size()) - 1);
  compile_rules();  // the consequent table gets a column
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
      build_plan();
      compile_rules();  // plan positions (and the padding slots) moved
    } else {
      compile_inputs();
    }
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
  // The plan: in place if the term keeps its kind (and its position), else rebuilt.
  const int k = input_offset_[i] + t;
  if (k >= static_cast<int>(plan_pos_.size())) return;  // being built: compile_inputs plans
  const int p = plan_pos_[k];
  const int kind = c.shape == Shape::Gauss ? 0 : c.shape == Shape::Sig ? 1 : 2;
  const int was = p < plan_ng_ ? 0 : p < plan_ng_ + plan_ns_ ? 1 : 2;
  if (kind != was) {
    build_plan();
    compile_rules();  // slots are plan positions
    return;
  }
  plan_a_[p] = kind == 0 ? c.p[0] : kind == 1 ? -c.p[0] : 0.0;
  plan_b_[p] = c.p[1];
  plan_cl_[p] = c.core_left;
  plan_cr_[p] = c.core_right;
  plan_ll_[p] = c.lag_left;
  plan_lr_[p] = c.lag_right;
  plan_il_[p] = c.inv_left;
  plan_ir_[p] = c.inv_right;
  plan_sc_[p] = c.scale;
  update_plan_sym(p);
}

void FuzzySystem::update_plan_sym(int p) {
  auto same = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  const int q = p & ~1;
  plan_sym_[q / 2] = same(plan_ll_[q], plan_lr_[q]) && same(plan_il_[q], plan_ir_[q]) &&
                     same(plan_ll_[q + 1], plan_lr_[q + 1]) && same(plan_il_[q + 1], plan_ir_[q + 1]);
  plan_all_sym_ = std::all_of(plan_sym_.begin(), plan_sym_.end(), [](char c) { return c != 0; });
  plan_unit_scale_ = std::all_of(plan_sc_.begin(), plan_sc_.end(), [](double v) { return v == 1.0; });
}

void FuzzySystem::build_plan() {
  const int T = static_cast<int>(compiled_terms_.size());
  plan_size_ = (T + 1) / 2 * 2;
  for (auto* v : {&plan_term_, &plan_pos_, &plan_in_}) {
    v->reserve(plan_size_);  // a later kind change then allocates nothing
    v->assign(plan_size_, 0);
  }
  for (auto* v : {&plan_a_, &plan_b_, &plan_cl_, &plan_cr_, &plan_ll_, &plan_lr_, &plan_il_, &plan_ir_,
                  &plan_sc_}) {
    v->reserve(plan_size_);
    v->assign(plan_size_, 1.0);  // the pad (odd T): harmless values, never read by a rule
  }
  // Term -> input in plan_pos_ for now; then the terms by kind, in term order within a kind.
  for (std::size_t i = 0; i < inputs_.size(); ++i)
    for (std::size_t t = 0; t < inputs_[i].terms.size(); ++t) plan_pos_[input_offset_[i] + t] = int(i);
  int n = 0;
  for (int kind = 0; kind < 3; ++kind) {
    for (int k = 0; k < T; ++k) {
      const Shape sh = compiled_terms_[k].shape;
      if ((sh == Shape::Gauss ? 0 : sh == Shape::Sig ? 1 : 2) == kind) plan_term_[n++] = k;
    }
    if (kind == 0) plan_ng_ = n;
    if (kind == 1) plan_ns_ = n - plan_ng_;
  }
  for (int p = 0; p < T; ++p) plan_in_[p] = plan_pos_[plan_term_[p]];
  plan_pos_.resize(T);
  for (int p = 0; p < T; ++p) {
    const int k = plan_term_[p];
    plan_pos_[k] = p;
    const CompiledTerm& c = compiled_terms_[k];
    plan_a_[p] = p < plan_ng_ ? c.p[0] : p < plan_ng_ + plan_ns_ ? -c.p[0] : 0.0;
    plan_b_[p] = c.p[1];
    plan_cl_[p] = c.core_left;
    plan_cr_[p] = c.core_right;
    plan_ll_[p] = c.lag_left;
    plan_lr_[p] = c.lag_right;
    plan_il_[p] = c.inv_left;
    plan_ir_[p] = c.inv_right;
    plan_sc_[p] = c.scale;
  }
  plan_sym_.reserve(plan_size_ / 2);
  plan_sym_.assign(plan_size_ / 2, 0);
  for (int p = 0; p < plan_size_; p += 2) update_plan_sym(p);
}

void FuzzySystem::compile_inputs() {
  input_offset_.assign(inputs_.size(), 0);
  int off = 0;
  for (std::size_t i = 0; i < inputs_.size(); ++i) {
    input_offset_[i] = off;
    off += static_cast<int>(inputs_[i].terms.size());
  }
  compiled_terms_.resize(off);
  plan_pos_.clear();  // compile_term leaves the plan to build_plan
  for (std::size_t i = 0; i < inputs_.size(); ++i)
    for (std::size_t t = 0; t < inputs_[i].terms.size(); ++t) compile_term(int(i), int(t));
  build_plan();
  compile_rules();  // slots are plan positions
}

void FuzzySystem::compile_rules() {
  ant_term_.clear();
  ant_offset_.assign(1, 0);
  ant_slot_.clear();
  rule_w_.clear();
  cons_slot_.clear();
  all_and_ = weights_one_ = true;
  has_not_ = false;
  for (auto& u : used_curves_) u.clear();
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

// Antecedents as plan positions (~position if NOT); also the rule's flat entries.
void FuzzySystem::append_antecedents(const Rule& r) {
  for (std::size_t i = 0; i < r.antecedents.size(); ++i) {
    const int a = r.antecedents[i];
    if (a == 0) continue;
    const int k = plan_pos_[input_offset_[i] + (a > 0 ? a : -a) - 1];
    ant_term_.push_back(a > 0 ? k : ~k);
    if (a < 0) has_not_ = true;
  }
  ant_offset_.push_back(static_cast<int>(ant_term_.size()));
  rule_w_.push_back(r.weight);
  if (r.weight != 1.0) weights_one_ = false;
  for (std::size_t o = 0; o < outputs_.size(); ++o) {
    const int c = o < r.consequents.size() ? r.consequents[o] : 0;
    cons_slot_.push_back(c == 0 ? 0 : 2 * (curve_index(c) + 1));  // offset of its group pair
    if (c == 0) continue;
    std::vector<int>& u = used_curves_[o];
    const auto at = std::lower_bound(u.begin(), u.end(), curve_index(c));
    if (at == u.end() || *at != curve_index(c)) u.insert(at, curve_index(c));
  }
}

void FuzzySystem::append_slots(std::size_t r) {
  const int T = plan_size_;
  const int b = ant_offset_[r], e = ant_offset_[r + 1];
  // Pad with 1 for AND, 0 for OR. A rule whose antecedents are all "don't care" is then
  // the empty minimum 1 (AND: fires at its weight) or the empty maximum 0 (OR: never), as
  // in MathWorks' evaluator (fis.c reads a don't-care as 1 under AND, 0 under OR).
  const int pad = rules_[r].connective != Connective::And ? 2 * T + 1 : 2 * T;
  if (rules_[r].connective != Connective::And) all_and_ = false;
  for (int q = 0; q < slot_width_; ++q) {
    if (b + q >= e) {
      ant_slot_.push_back(2 * pad);  // offsets of the pairs, in doubles
      continue;
    }
    const int k = ant_term_[b + q];
    ant_slot_.push_back(2 * (k >= 0 ? k : T + ~k));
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
