// FuzzySystem: a Mamdani or Sugeno fuzzy inference system, interval type-2 or type-1
// (MATLAB's mamfistype2 / mamfis / sugfistype2 / sugfis). A copyable value type.
//
// Evaluation is const and allocates nothing: all scratch memory lives in a Workspace
// made once (one per thread) by make_workspace(). Output MFs are sampled on the output
// grid whenever the system changes, so an evaluation only fuzzifies the inputs, fires
// the rules, clips and aggregates the cached curves and type-reduces.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "iaofc/fuzzy/membership.hpp"
#include "iaofc/fuzzy/rule.hpp"
#include "iaofc/fuzzy/type_reducer.hpp"
#include "iaofc/fuzzy/variable.hpp"

namespace iaofc::fuzzy {

enum class SystemType { Mamdani, Sugeno };
enum class AndMethod { Min, Prod };
enum class OrMethod { Max, ProbOr };
enum class ImpMethod { Min, Prod };
enum class AggMethod { Max, Sum, ProbOr };
enum class VariableKind { Input, Output };
// MATLAB's DefuzzificationMethod. Mamdani: centroid (type-1 and type-2; type-2 through the
// type reduction), bisector, mom, som, lom (type-1 only). Sugeno: wtaver (both), wtsum
// (type-1 only).
enum class DefuzzMethod { Centroid, Bisector, MOM, SOM, LOM, WtAver, WtSum };

// MATLAB names: "min"/"prod", "max"/"probor", "min"/"prod", "max"/"sum"/"probor".
const char* method_name(AndMethod m);
const char* method_name(OrMethod m);
const char* method_name(ImpMethod m);
const char* method_name(AggMethod m);
AndMethod parse_and_method(const std::string& s);  // all parse_* throw std::invalid_argument
OrMethod parse_or_method(const std::string& s);
ImpMethod parse_imp_method(const std::string& s);
AggMethod parse_agg_method(const std::string& s);
// Octave's fuzzy-logic-toolkit names are read as their MATLAB equivalents:
// algebraic_product = prod (AND, implication), algebraic_sum = probor (OR, aggregation).
const char* method_name(DefuzzMethod m);
DefuzzMethod parse_defuzz_method(const std::string& s);

// Where an MF lives: input or output variable index, term index (all 0-based).
struct MfLocation {
  VariableKind kind;
  int variable;
  int term;
};

class FuzzySystem;

// Per-thread scratch memory for FuzzySystem::evaluate, and after each evaluation the
// intermediate results (firing intervals, aggregated curves) for introspection.
class Workspace {
 public:
  Workspace() = default;
  // Firing interval of every rule in the last evaluation (after the rule weight).
  const std::vector<double>& firing_lower() const { return fire_lo_; }
  const std::vector<double>& firing_upper() const { return fire_up_; }
  // Aggregated lower/upper output curves on the output's grid (Mamdani only).
  const double* aggregate_lower(int output) const { return agg_lo_.data() + output * stride_; }
  const double* aggregate_upper(int output) const { return agg_up_.data() + output * stride_; }
  std::size_t num_points() const { return num_points_; }
  // [y_l, y_r] of each output in the last evaluation.
  Interval interval(int output) const { return intervals_[output]; }
  // True if no rule fired for this output (the output is then the middle of its range).
  bool no_rule_fired(int output) const { return no_fire_[output] != 0; }

 private:
  friend class FuzzySystem;
  std::size_t num_points_ = 0;
  std::size_t stride_ = 0;                 // num_points_ rounded up to the block size
  std::size_t num_terms_ = 0;              // input terms the workspace was made for
  std::vector<double> ext_;                // (lower, upper) pairs: terms, negated terms, 1, 0
  std::vector<double> exp_arg_;            // per plan position: exp argument, then the UMF
  std::vector<double> group_;              // per output: (lower, upper) per curve + 1 (max)
  std::vector<double> fire_lo_, fire_up_;  // per rule
  std::vector<double> group_lo_, group_up_;  // per output curve (max/sum of firing)
  std::vector<double> agg_lo_, agg_up_;    // per output x grid point (stride_ apart)
  std::vector<double> block_sums_;         // per block of the grid: sum y AL, AL, y AU, AU
  std::vector<int> item_curve_;            // clipped curves of this output: which, and
  std::vector<double> item_lo_, item_up_;  // the firing they are clipped at
  std::vector<double> pt_x_, pt_lo_, pt_up_;  // Sugeno: rule outputs and weights
  std::vector<Interval> intervals_;
  std::vector<char> no_fire_;
};

class FuzzySystem {
 public:
  explicit FuzzySystem(std::string name = "fis", SystemType type = SystemType::Mamdani,
                       bool type2 = true);

  // ---- building (all validated; on error nothing is changed) ----
  int add_input(const std::string& name, double min, double max);   // returns its index
  int add_output(const std::string& name, double min, double max);
  // MATLAB allows several MFs of a variable to share a name (the .fis reader passes true);
  // by name, the first one is found.
  int add_term(VariableKind kind, int variable, const std::string& name, const Membership& mf,
               bool allow_duplicate_name = false);
  void add_rule(const Rule& rule);
  void set_rules(const std::vector<Rule>& rules);
  void clear_rules();
  void set_name(const std::string& name);  // no quotes or newlines (it goes into .fis files)
  void set_and_method(AndMethod m) { and_ = m; update_paths(); }
  void set_or_method(OrMethod m) { or_ = m; update_paths(); }
  void set_imp_method(ImpMethod m) { imp_ = m; update_paths(); }
  void set_agg_method(AggMethod m) { agg_ = m; update_paths(); }
  void set_type_reduction(TypeReduction m) { tr_ = m; }
  // Throws std::invalid_argument for a method this system type does not take.
  void set_defuzz_method(DefuzzMethod m);
  // Output grid size, in [2, kMaxNumPoints] (default 101).
  static constexpr int kMaxNumPoints = 1000000;
  void set_num_points(int n);
  void set_range(VariableKind kind, int variable, double min, double max);

  // ---- inspection ----
  const std::string& name() const { return name_; }
  SystemType type() const { return type_; }
  bool is_type2() const { return type2_; }
  std::size_t num_inputs() const { return inputs_.size(); }
  std::size_t num_outputs() const { return outputs_.size(); }
  std::size_t num_rules() const { return rules_.size(); }
  const Variable& input(int i) const { return inputs_.at(i); }
  const Variable& output(int o) const { return outputs_.at(o); }
  const Variable& variable(VariableKind kind, int i) const;
  const std::vector<Variable>& inputs() const { return inputs_; }
  const std::vector<Variable>& outputs() const { return outputs_; }
  const std::vector<Rule>& rules() const { return rules_; }
  int find_input(const std::string& name) const;   // -1 if absent
  int find_output(const std::string& name) const;
  AndMethod and_method() const { return and_; }
  OrMethod or_method() const { return or_; }
  ImpMethod imp_method() const { return imp_; }
  AggMethod agg_method() const { return agg_; }
  TypeReduction type_reduction() const { return tr_; }
  DefuzzMethod defuzz_method() const { return defuzz_; }
  int num_points() const { return num_points_; }
  // Samples are stored in blocks of kBlock points (zero padded) so aggregation runs in registers.
  static constexpr std::size_t kBlock = 8;
  std::size_t stride() const { return (static_cast<std::size_t>(num_points_) + kBlock - 1) / kBlock * kBlock; }
  // The output grid linspace(min, max, num_points) of a Mamdani output.
  const std::vector<double>& grid(int output) const { return grids_.at(output); }
  // Cached samples of output term t on the grid (upper, lower).
  const double* sampled_upper(int output, int term) const;
  const double* sampled_lower(int output, int term) const;

  // ---- parameter access for tuning ----
  // Every MF: inputs in order (terms in order), then outputs.
  std::vector<MfLocation> mf_locations() const;
  const Membership& mf(const MfLocation& at) const;
  // Replace an MF (validated, throws std::invalid_argument naming variable/MF/value and
  // changes nothing on error). Re-samples the output curves. Allocates nothing when the
  // shape's parameter count is unchanged.
  void set_mf(const MfLocation& at, const Membership& mf);
  void set_mf(const MfLocation& at, Shape shape, const double* params, std::size_t n_params,
              double scale, double lag_left, double lag_right);
  // "input 'DistanceFront', MF 'Low'" (used in error messages).
  std::string describe(const MfLocation& at) const;

  // ---- evaluation: const, thread-safe with one Workspace per thread, allocation-free ----
  Workspace make_workspace() const;
  // False once the system changed shape since ws was made (evaluation would throw).
  bool fits(const Workspace& ws) const;
  // First output.
  double evaluate(const double* x, Workspace& ws) const;
  // All outputs into y[num_outputs()]; method overrides the system's type reduction.
  void evaluate(const double* x, double* y, Workspace& ws) const;
  void evaluate(const double* x, double* y, Workspace& ws, TypeReduction method) const;
  // [y_l, y_r] of the first output / of every output into y[num_outputs()].
  Interval evaluate_interval(const double* x, Workspace& ws) const;
  void evaluate_interval(const double* x, Interval* y, Workspace& ws,
                         TypeReduction method) const;
  // Throws std::invalid_argument naming the input if any x[i] is NaN or infinite.
  void check_inputs(const double* x) const;

  // Same rules and variables, every MF with lag 0 and scale 1, as a type-1 system.
  FuzzySystem to_type1() const;
  // Whole-system consistency (used by the .fis reader; building keeps it true).
  void validate() const;

 private:
  void run(const double* x, Workspace& ws, TypeReduction method) const;
  void run_mamdani_output(int o, Workspace& ws, TypeReduction method, bool grouped_by_firing) const;
  void run_sugeno_output(int o, const double* x, Workspace& ws, TypeReduction method) const;
  void resample(int output);
  void sample_term(int output, int term);
  void validate_rule(const Rule& r, std::size_t index) const;
  void check_mf_allowed(const std::string& where, VariableKind kind, const Membership& mf) const;
  void check_workspace(const Workspace& ws) const;
  void fuzzify(const double* x, Workspace& ws) const;
  void fire_min_max(Workspace& ws) const;
  void update_paths();
  void build_plan();
  // Index of the cached curve for consequent c (> 0 plain, < 0 negated): 2 per term.
  static int curve_index(int c) { return c > 0 ? 2 * (c - 1) : 2 * (-c - 1) + 1; }

  // Input terms and rule antecedents in a flat form for the hot loop, rebuilt (in place
  // where possible) whenever inputs, input MFs or rules change.
  struct CompiledTerm {
    Shape shape;
    double p[4];
    double scale, lag_left, lag_right, core_left, core_right;
    double inv_left, inv_right;  // 1 / (1 - lag), so fuzzification multiplies
  };
  void compile_term(int input, int term);
  void compile_inputs();
  void compile_rules();
  void compile_rule(std::size_t r);
  void append_antecedents(const Rule& r);
  void append_slots(std::size_t r);

  std::string name_;
  SystemType type_;
  bool type2_;
  AndMethod and_ = AndMethod::Min;
  OrMethod or_ = OrMethod::Max;
  ImpMethod imp_ = ImpMethod::Min;
  AggMethod agg_ = AggMethod::Max;
  TypeReduction tr_ = TypeReduction::KarnikMendel;
  DefuzzMethod defuzz_ = DefuzzMethod::Centroid;  // WtAver for Sugeno (constructor)
  int num_points_ = 101;
  std::vector<Variable> inputs_, outputs_;
  std::vector<Rule> rules_;
  std::vector<int> input_offset_;   // first term of input i in the fuzzified arrays
  std::vector<CompiledTerm> compiled_terms_;  // all input terms, input by input
  std::vector<int> ant_term_;       // per antecedent (don't-cares dropped): plan position, ~position if NOT
  std::vector<int> ant_offset_;     // rule r's antecedents: [ant_offset_[r], ant_offset_[r + 1])
  // The same in fixed-width rows for min/max firing: slot_width_ offsets (in doubles) per rule
  // of (lower, upper) pairs in the workspace's ext_ (negated terms after the plain ones, padded
  // with the identity).
  std::vector<int> ant_slot_;
  int slot_width_ = 1;
  // Fuzzification plan: input terms in the order Gaussians [0, plan_ng_), sigmoids [plan_ng_,
  // plan_ng_ + plan_ns_), other shapes, padded to an even count plan_size_ (SSE2 pairs), so
  // that the exp arguments are contiguous and no pass branches on the shape. The workspace's
  // pairs and the rules' slots are indexed by plan position. Rebuilt when a term's kind
  // changes or terms are added; a same-kind set_mf updates its position in place.
  int plan_ng_ = 0, plan_ns_ = 0, plan_size_ = 0;
  std::vector<int> plan_term_, plan_pos_, plan_in_;  // position -> term, term -> position, input
  std::vector<double> plan_a_, plan_b_;              // Gauss: sigma, centre; Sig: -slope, midpoint
  std::vector<double> plan_cl_, plan_cr_, plan_ll_, plan_lr_, plan_il_, plan_ir_, plan_sc_;
  // Per pair of positions: both terms have the same lag (and 1 / (1 - lag)) on both sides, bit
  // for bit, so the LMF needs no side test.
  std::vector<char> plan_sym_;
  bool plan_all_sym_ = true, plan_unit_scale_ = true;  // every pair symmetric, every scale 1
  void update_plan_sym(int p);
  // Rules in flat form for the min/max path: weights, whether every rule is AND, every weight
  // 1 (the product is then skipped: f * 1 == f), any NOT antecedent (else the negated pairs
  // are not formed); per rule and output the consequent's slot in the workspace's group
  // pairs, as an offset in doubles (0: none, else 2 (curve + 1)); per output the curves some
  // rule uses, ascending.
  std::vector<double> rule_w_;
  bool all_and_ = true, weights_one_ = true, has_not_ = false;
  std::vector<int> cons_slot_;
  std::vector<std::vector<int>> used_curves_;
  // Decided when methods or the system change: min/max firing, and (Mamdani, max
  // aggregation) consequents grouped while the rules fire.
  bool min_max_ = true, group_in_firing_ = true;
  std::size_t max_curves_ = 0;      // 2 x the most terms of any output (workspace size check)
  std::vector<std::vector<double>> grids_, grids_pad_;
  std::vector<std::vector<double>> samples_up_, samples_lo_;  // per output: curves x points
};

}  // namespace iaofc::fuzzy
