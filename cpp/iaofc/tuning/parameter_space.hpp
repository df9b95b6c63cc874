// ParameterSpace: a controller's membership-function parameters as one named, bounded
// vector (the paper's Table 7 quantities: upper parameters, lower scale, lower lag).
//
// Names are "<Variable>.<Term>.<param>", e.g. "DistanceFront.Low.sigma", "Steer.No.scale",
// "Turn.Left.lag". Bounds come from each variable's range. Decoding never fails: values
// are clipped to their bounds (NaN -> the middle of the bounds), the feet of trimf/trapmf/
// pimf/smf/... are sorted, widths stay positive, scale in (0, 1], lag in [0, 1) — so every
// vector, in the box or not, decodes to a valid system.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "iaofc/fuzzy/fuzzy_system.hpp"

namespace iaofc::tuning {

enum class ParamKind { Upper, Scale, Lag, LagLeft, LagRight };

// One scalar of the vector: which MF, which quantity, which upper-parameter index.
struct Parameter {
  std::string name;
  fuzzy::MfLocation at;
  ParamKind kind;
  int index = -1;  // position in Membership::params for Upper, else -1
  double lower = 0.0, upper = 0.0;
};

// Which parameters are free. Built from a spec string by parse(): comma-separated tokens,
// each "all", "upper", "lower" (scale and lag), "inputs", "outputs" (alias "output"), or a
// glob pattern over names ('*' and '?'); tokens of the same group combine with OR, groups with
// AND ("lower,outputs" = the output's lower-MF parameters). Freeze patterns remove names.
struct Selection {
  bool upper = true, lower = true, inputs = true, outputs = true;
  std::vector<std::string> only;    // if non-empty, a name must match one of these
  std::vector<std::string> freeze;  // a name matching one of these is fixed at the base value
  bool split_lag = false;           // one lag per side (lag_left, lag_right) instead of one shared lag
  // Search box: 0 = the full bounds; r in (0, 1] = the base value +/- r * (full width), cut to the
  // full bounds (a trust region around the designed controller). Decoding still accepts the
  // full bounds, so any vector stays valid.
  double radius = 0.0;

  static Selection parse(const std::string& spec, const std::vector<std::string>& freeze = {},
                         bool split_lag = false, double radius = 0.0);  // throws std::invalid_argument on an empty spec
};

// '*' matches any run of characters, '?' one character; the whole name must match.
bool glob_match(const std::string& pattern, const std::string& name);

class ParameterSpace {
 public:
  using Vector = Eigen::VectorXd;

  // base: the controller whose frozen parameters are kept and whose shapes are tuned.
  // Throws std::invalid_argument if nothing is left to tune or a freeze/only pattern matches
  // no parameter (a typo should not silently tune everything).
  explicit ParameterSpace(const fuzzy::FuzzySystem& base, const Selection& selection = {});

  int dim() const { return static_cast<int>(free_.size()); }
  const std::vector<std::string>& names() const { return names_; }
  // The search box (see Selection::radius) and the full bounds decoding clips to.
  const Vector& lower() const { return lower_; }
  const Vector& upper() const { return upper_; }
  const Vector& hard_lower() const { return hard_lower_; }
  const Vector& hard_upper() const { return hard_upper_; }
  const fuzzy::FuzzySystem& base() const { return base_; }
  // Every parameter of the controller (free and frozen) and which of them are free.
  const std::vector<Parameter>& all_parameters() const { return all_; }
  const std::vector<int>& free_indices() const { return free_; }

  // The free parameters' values in sys (must have the base's variables, terms and shapes).
  // Values are not clipped: a system outside the bounds encodes outside the box.
  Vector encode(const fuzzy::FuzzySystem& sys) const;
  // x (length dim()) -> a valid system. The in-place form reuses into's storage (into must be
  // a copy of base() or of base().to_type1(), or a previous decode) and allocates nothing: the
  // tuning hot path. Into a type-1 system only the upper MFs are decoded (scale 1, lag 0).
  fuzzy::FuzzySystem decode(const double* x) const;
  void decode_into(const double* x, fuzzy::FuzzySystem& into) const;
  // The values decoding would use for x: clipped, sorted, as a vector in the box.
  Vector repair(const double* x) const;

  // Throws std::invalid_argument naming the MF if sys does not have the base's structure.
  void check_compatible(const fuzzy::FuzzySystem& sys) const;

 private:
  struct MfSlot {  // where one MF's parameters are in all_
    fuzzy::MfLocation at;
    int first = 0, count = 0;
  };
  // Assemble the MF of slot s from x (free) and base (frozen) and repair it.
  void build_mf(const MfSlot& s, const double* x, double* params, double& scale, double& lag_l,
                double& lag_r) const;

  fuzzy::FuzzySystem base_;
  std::vector<Parameter> all_;
  std::vector<int> free_;          // indices into all_
  std::vector<int> position_;      // all_ index -> position in x, or -1 if frozen
  std::vector<double> base_value_; // all_ index -> the base's value
  std::vector<MfSlot> slots_;
  std::vector<std::string> names_;
  Vector lower_, upper_, hard_lower_, hard_upper_;
};

}  // namespace iaofc::tuning
