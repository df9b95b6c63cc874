// The names of the fuzzy operators and defuzzification methods (MATLAB's, and Octave's
// fuzzy-logic-toolkit aliases) and their parsing.
#include <stdexcept>
#include <string>

#include "iaofc/fuzzy/fuzzy_system.hpp"

namespace iaofc::fuzzy {

namespace {
[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }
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

}  // namespace iaofc::fuzzy
