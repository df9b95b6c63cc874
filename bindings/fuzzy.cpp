// iaofc._core.fuzzy: the fuzzy engine for Python. Converts arguments (names as strings,
// numpy arrays as buffers) and releases the GIL around batch work; logic is in cpp/.
#include "common.hpp"

#include <iterator>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "iaofc/fuzzy/batch_evaluator.hpp"
#include "iaofc/fuzzy/fis_format.hpp"
#include "iaofc/fuzzy/fuzzy_system.hpp"
#include "iaofc/fuzzy/presets.hpp"

namespace iaofc::bind {
namespace {
using namespace iaofc::fuzzy;
using namespace nb::literals;
using RowsIn = nb::ndarray<const double, nb::ndim<2>, nb::c_contig, nb::device::cpu>;
using RowsOut = nb::ndarray<double, nb::ndim<2>, nb::c_contig, nb::device::cpu>;
using VecIn = nb::ndarray<const double, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using VecOut = nb::ndarray<double, nb::ndim<1>, nb::c_contig, nb::device::cpu>;

VariableKind kind_of(const std::string& s) {
  if (s == "input") return VariableKind::Input;
  if (s == "output") return VariableKind::Output;
  throw std::invalid_argument("variable kind must be 'input' or 'output', got '" + s + "'");
}
SystemType type_of(const std::string& s) {
  if (s == "mamdani") return SystemType::Mamdani;
  if (s == "sugeno") return SystemType::Sugeno;
  throw std::invalid_argument("system type must be 'mamdani' or 'sugeno', got '" + s + "'");
}
void check_columns(std::size_t cols, std::size_t want) {
  if (cols != want)
    throw std::invalid_argument("x must have " + std::to_string(want) + " columns (one per input), got " +
                                std::to_string(cols));
}
}  // namespace

void init_fuzzy(nb::module_ m) {
  nb::class_<ShapeInfo>(m, "ShapeInfo",
                        "One MF shape as the engine knows it (kShapeTable in iaofc/fuzzy/shape_info.hpp).")
      .def_prop_ro("name", [](const ShapeInfo& s) { return std::string(s.name); }, "MATLAB's name.")
      .def_prop_ro("num_params",
                   [](const ShapeInfo& s) {
                     return s.num_params ? std::optional<std::size_t>(s.num_params) : std::nullopt;
                   },
                   "Parameter count; None for linear (num_inputs + 1).")
      .def_prop_ro("param_names",
                   [](const ShapeInfo& s) { return std::vector<std::string>(s.param_names, s.param_names + s.num_params); },
                   "Parameter names in MATLAB's order (linear: none).")
      .def_prop_ro("roles",
                   [](const ShapeInfo& s) {
                     std::vector<std::string> r;
                     for (std::size_t k = 0; k < s.num_params; ++k) r.emplace_back(param_role_name(s.roles[k]));
                     return r;
                   },
                   "Per parameter: 'position', 'width', 'exponent' or 'slope'.")
      .def_ro("ordered_feet", &ShapeInfo::ordered_feet,
              "The first ordered_feet parameters must be non-decreasing (0: none).")
      .def_ro("sugeno", &ShapeInfo::sugeno, "A Sugeno consequent (constant, linear): no lower MF.")
      .def_ro("default_lag", &ShapeInfo::default_lag,
              "The lower-MF lag a type-2 system gives it when none is given (MATLAB's default).")
      .def("__repr__", [](const ShapeInfo& s) { return std::string("<ShapeInfo '") + s.name + "'>"; });
  m.def("shapes", []() { return std::vector<ShapeInfo>(std::begin(kShapeTable), std::end(kShapeTable)); },
        "Every MF shape, in the order of MATLAB's documentation.");

  nb::class_<Membership>(m, "Membership", "An MF (read-only copy): shape, upper parameters, lower scale and lag.")
      .def_prop_ro("shape", [](const Membership& mf) { return std::string(shape_name(mf.shape)); })
      .def_ro("params", &Membership::params, "Upper MF parameters, MATLAB's order.")
      .def_ro("scale", &Membership::scale, "Peak of the lower MF.")
      .def_ro("lag_left", &Membership::lag_left)
      .def_ro("lag_right", &Membership::lag_right);
  nb::class_<Term>(m, "Term", "A named MF of a variable (read-only copy).")
      .def_ro("name", &Term::name)
      .def_ro("mf", &Term::mf);
  nb::class_<Variable>(m, "Variable", "An input or output (read-only copy): name, range and terms.")
      .def_ro("name", &Variable::name)
      .def_ro("min", &Variable::min)
      .def_ro("max", &Variable::max)
      .def_ro("terms", &Variable::terms, "The terms in index order (1-based in rules).");
  nb::class_<Rule>(m, "Rule", "MATLAB's rule row (read-only copy).")
      .def_ro("antecedents", &Rule::antecedents, "1-based term index per input, 0 = don't care, < 0 = NOT.")
      .def_ro("consequents", &Rule::consequents, "1-based term index per output, 0 = none.")
      .def_ro("weight", &Rule::weight)
      .def_prop_ro("connective", [](const Rule& r) { return static_cast<int>(r.connective); },
                   "1 = AND, 2 = OR.");

  nb::class_<Workspace>(m, "Workspace", "Per-thread scratch memory for FuzzySystem evaluation.");

  nb::class_<FuzzySystem>(m, "FuzzySystem", "Native Mamdani/Sugeno IT2 or type-1 fuzzy system.")
      .def("__init__",
           [](FuzzySystem* self, const std::string& name, const std::string& type, bool type2) {
             new (self) FuzzySystem(name, type_of(type), type2);
           },
           "name"_a, "type"_a = "mamdani", "type2"_a = true)
      .def("copy", [](const FuzzySystem& f) { return FuzzySystem(f); })
      .def_prop_rw("name", &FuzzySystem::name, &FuzzySystem::set_name)
      .def_prop_ro("type", [](const FuzzySystem& f) {
        return std::string(f.type() == SystemType::Mamdani ? "mamdani" : "sugeno");
      })
      .def_prop_ro("is_type2", &FuzzySystem::is_type2)
      .def_prop_ro("num_inputs", &FuzzySystem::num_inputs)
      .def_prop_ro("num_outputs", &FuzzySystem::num_outputs)
      .def_prop_ro("num_rules", &FuzzySystem::num_rules)
      .def_prop_rw("and_method", [](const FuzzySystem& f) { return std::string(method_name(f.and_method())); },
                   [](FuzzySystem& f, const std::string& s) { f.set_and_method(parse_and_method(s)); })
      .def_prop_rw("or_method", [](const FuzzySystem& f) { return std::string(method_name(f.or_method())); },
                   [](FuzzySystem& f, const std::string& s) { f.set_or_method(parse_or_method(s)); })
      .def_prop_rw("imp_method", [](const FuzzySystem& f) { return std::string(method_name(f.imp_method())); },
                   [](FuzzySystem& f, const std::string& s) { f.set_imp_method(parse_imp_method(s)); })
      .def_prop_rw("agg_method", [](const FuzzySystem& f) { return std::string(method_name(f.agg_method())); },
                   [](FuzzySystem& f, const std::string& s) { f.set_agg_method(parse_agg_method(s)); })
      .def_prop_rw("type_reduction",
                   [](const FuzzySystem& f) { return std::string(type_reduction_name(f.type_reduction())); },
                   [](FuzzySystem& f, const std::string& s) { f.set_type_reduction(parse_type_reduction(s)); })
      .def_prop_rw("defuzz_method",
                   [](const FuzzySystem& f) { return std::string(method_name(f.defuzz_method())); },
                   [](FuzzySystem& f, const std::string& s) { f.set_defuzz_method(parse_defuzz_method(s)); })
      .def_prop_rw("num_points", &FuzzySystem::num_points, &FuzzySystem::set_num_points)
      .def("add_input", &FuzzySystem::add_input, "name"_a, "min"_a, "max"_a)
      .def("add_output", &FuzzySystem::add_output, "name"_a, "min"_a, "max"_a)
      .def("add_term",
           [](FuzzySystem& f, const std::string& kind, int var, const std::string& name,
              const std::string& shape, std::vector<double> params, double scale, double lag_left,
              double lag_right, bool allow_duplicate_name) {
             return f.add_term(kind_of(kind), var, name,
                               Membership(parse_shape(shape), std::move(params), scale, lag_left, lag_right),
                               allow_duplicate_name);
           },
           "kind"_a, "variable"_a, "name"_a, "shape"_a, "params"_a, "scale"_a, "lag_left"_a, "lag_right"_a,
           "allow_duplicate_name"_a = false)
      .def("set_mf",
           [](FuzzySystem& f, const std::string& kind, int var, int term, const std::string& shape,
              const std::vector<double>& params, double scale, double lag_left, double lag_right) {
             f.set_mf(MfLocation{kind_of(kind), var, term}, parse_shape(shape), params.data(),
                      params.size(), scale, lag_left, lag_right);
           },
           "kind"_a, "variable"_a, "term"_a, "shape"_a, "params"_a, "scale"_a, "lag_left"_a, "lag_right"_a)
      .def("set_range",
           [](FuzzySystem& f, const std::string& kind, int var, double lo, double hi) {
             f.set_range(kind_of(kind), var, lo, hi);
           },
           "kind"_a, "variable"_a, "min"_a, "max"_a)
      .def("add_rule",
           [](FuzzySystem& f, std::vector<int> ants, std::vector<int> cons, double weight, int conn) {
             if (conn != 1 && conn != 2)
               throw std::invalid_argument("rule connective must be 1 (AND) or 2 (OR), got " + std::to_string(conn));
             Rule r{std::move(ants), std::move(cons), weight, conn == 1 ? Connective::And : Connective::Or};
             f.add_rule(r);
           },
           "antecedents"_a, "consequents"_a, "weight"_a = 1.0, "connective"_a = 1)
      .def("clear_rules", &FuzzySystem::clear_rules)
      .def("find", [](const FuzzySystem& f, const std::string& kind, const std::string& name) {
        return kind_of(kind) == VariableKind::Input ? f.find_input(name) : f.find_output(name);
      }, "kind"_a, "name"_a, "Index of the variable called name, -1 if none.")
      .def("find_term",
           [](const FuzzySystem& f, const std::string& kind, int i, const std::string& name) {
             return f.variable(kind_of(kind), i).find_term(name);
           },
           "kind"_a, "index"_a, "name"_a, "Index of the variable's MF called name, -1 if none.")
      .def("variable",
           [](const FuzzySystem& f, const std::string& kind, int i) { return f.variable(kind_of(kind), i); },
           "kind"_a, "index"_a, "A copy of one input or output.")
      .def("variable_name",
           [](const FuzzySystem& f, const std::string& kind, int i) { return f.variable(kind_of(kind), i).name; },
           "kind"_a, "index"_a, "The name of one input or output (without copying its terms).")
      .def("rules", [](const FuzzySystem& f) { return f.rules(); }, "A copy of the rules.")
      .def("grid",
           [](const FuzzySystem& f, int o) {
             const auto& g = f.grid(o);
             return std::vector<double>(g.begin(), g.end());
           },
           "output"_a)
      .def("membership",
           [](const FuzzySystem& f, const std::string& kind, int var, int term, VecIn x, VecOut upper,
              VecOut lower) {
             const Membership& mf = f.mf(MfLocation{kind_of(kind), var, term});
             if (upper.shape(0) != x.shape(0) || lower.shape(0) != x.shape(0))
               throw std::invalid_argument("membership: output buffers must match x");
             for (std::size_t j = 0; j < x.shape(0); ++j) {
               const double u = mf.upper(x(j));
               upper(j) = u;
               lower(j) = f.is_type2() ? mf.lower_from_upper(x(j), u) : u;
             }
           },
           "kind"_a, "variable"_a, "term"_a, "x"_a, "upper"_a, "lower"_a)
      .def("make_workspace", &FuzzySystem::make_workspace)
      .def("evaluate_row",
           [](const FuzzySystem& f, VecIn x, Workspace& ws, const std::string& method, VecOut yl,
              VecOut yr) {
             if (x.shape(0) != f.num_inputs() || yl.shape(0) != f.num_outputs() || yr.shape(0) != f.num_outputs())
               throw std::invalid_argument("evaluate_row: expected " + std::to_string(f.num_inputs()) + " inputs");
             f.check_inputs(x.data());
             if (!f.fits(ws)) ws = f.make_workspace();  // the system changed shape since
             double* y = yl.data();  // the midpoints are not needed: read the intervals
             f.evaluate(x.data(), y, ws, parse_type_reduction(method));
             for (std::size_t o = 0; o < f.num_outputs(); ++o) {
               yl(o) = ws.interval(int(o)).lower;
               yr(o) = ws.interval(int(o)).upper;
             }
           },
           "x"_a, "workspace"_a, "method"_a, "y_lower"_a, "y_upper"_a)
      .def("evaluate_first",
           [](const FuzzySystem& f, VecIn x, Workspace& ws, const std::string& method) {
             if (x.shape(0) != f.num_inputs() || f.num_outputs() == 0)
               throw std::invalid_argument("x must have " + std::to_string(f.num_inputs()) + " values, got " +
                                           std::to_string(x.shape(0)));
             f.check_inputs(x.data());
             if (!f.fits(ws)) ws = f.make_workspace();
             double y;  // all outputs are computed; the first one's interval is returned
             std::vector<double> dummy;
             if (f.num_outputs() == 1) {
               f.evaluate(x.data(), &y, ws, method.empty() ? f.type_reduction() : parse_type_reduction(method));
             } else {
               dummy.resize(f.num_outputs());
               f.evaluate(x.data(), dummy.data(), ws, method.empty() ? f.type_reduction() : parse_type_reduction(method));
             }
             return std::make_pair(ws.interval(0).lower, ws.interval(0).upper);
           },
           "x"_a, "workspace"_a, "method"_a, "(y_l, y_r) of the first output; method '' = the system's")
      .def("evaluate_batch",
           [](const FuzzySystem& f, RowsIn X, RowsOut yl, RowsOut yr, const std::string& method,
              int num_threads) {
             check_columns(X.shape(1), f.num_inputs());
             if (yl.shape(0) != X.shape(0) || yr.shape(0) != X.shape(0) || yl.shape(1) != f.num_outputs() ||
                 yr.shape(1) != f.num_outputs())
               throw std::invalid_argument("evaluate_batch: output buffers have the wrong shape");
             const TypeReduction m = parse_type_reduction(method);
             // A small batch (well under a millisecond) runs serially under the GIL; a larger
             // one releases it and evaluates a copy (about as costly as 100-200 rows), so that
             // another thread may change f meanwhile (docs/threads.md).
             if (X.shape(0) < 1024) {
               evaluate_batch_interval(f, X.data(), X.shape(0), yl.data(), yr.data(), m, 1);
               return;
             }
             const FuzzySystem snapshot = f;
             nb::gil_scoped_release release;
             evaluate_batch_interval(snapshot, X.data(), X.shape(0), yl.data(), yr.data(), m, num_threads);
           },
           "x"_a, "y_lower"_a, "y_upper"_a, "method"_a, "num_threads"_a = 0)
      .def("trace",
           [](const FuzzySystem& f, VecIn x, const std::string& method) {
             if (x.shape(0) != f.num_inputs())
               throw std::invalid_argument("expected " + std::to_string(f.num_inputs()) + " inputs, got " +
                                           std::to_string(x.shape(0)));
             f.check_inputs(x.data());
             Workspace ws = f.make_workspace();
             std::vector<Interval> iv(f.num_outputs());
             f.evaluate_interval(x.data(), iv.data(), ws, parse_type_reduction(method));
             std::vector<std::tuple<double, double, bool, std::vector<double>, std::vector<double>>> outs;
             for (std::size_t o = 0; o < f.num_outputs(); ++o) {
               const double* al = ws.aggregate_lower(int(o));
               const double* au = ws.aggregate_upper(int(o));
               const std::size_t n = f.type() == SystemType::Mamdani ? ws.num_points() : 0;
               outs.emplace_back(iv[o].lower, iv[o].upper, ws.no_rule_fired(int(o)),
                                 std::vector<double>(al, al + n), std::vector<double>(au, au + n));
             }
             return std::make_tuple(ws.firing_lower(), ws.firing_upper(), outs);
           },
           "x"_a, "method"_a, "(firing_lower, firing_upper, [(y_l, y_r, no_rule_fired, agg_lower, agg_upper)])")
      .def("to_type1", &FuzzySystem::to_type1)
      .def("to_fis", [](const FuzzySystem& f) { return to_fis(f); });

  m.def("parse_fis", static_cast<FuzzySystem (*)(const std::string&)>(&parse_fis), "text"_a, "Parse MATLAB .fis text (ValueError with the line number).");
  m.def("read_fis", &read_fis, "path"_a, "Read a MATLAB .fis file (ValueError with the line number).");
  m.def("parse_fis_bytes",
        [](nb::bytes data, const std::string& source) {
          return parse_fis(std::string(data.c_str(), data.size()), source);
        },
        "data"_a, "source"_a,
        "Parse the bytes of a .fis file (checked to be UTF-8); errors start with source.");
  m.def("paper_controller", &paper_controller, "table"_a, "The paper's controller, Table 1 or 7.");
  m.attr("MAX_NUM_POINTS") = FuzzySystem::kMaxNumPoints;
  m.attr("MAX_BATCH_THREADS") = kMaxBatchThreads;
  m.def("max_threads", &batch_max_threads, "Threads a native batch uses by default.");
}

}  // namespace iaofc::bind
