// .fis text format: round trips, the shipped preset files, malformed input.
#include <doctest/doctest.h>

#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include "iaofc/fuzzy/fis_format.hpp"
#include "iaofc/fuzzy/presets.hpp"

using namespace iaofc::fuzzy;
using VK = VariableKind;

namespace {
const char* kTipper = R"([System]
Name='tipper'
Type='mamdani'
Version=2.0
NumInputs=2
NumOutputs=1
NumRules=3
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='service'
Range=[0 10]
NumMFs=3
MF1='poor':'gaussmf',[1.5 0]
MF2='good':'gaussmf',[1.5 5]
MF3='excellent':'gaussmf',[1.5 10]

[Input2]
Name='food'
Range=[0 10]
NumMFs=2
MF1='rancid':'trapmf',[0 0 1 3]
MF2='delicious':'trapmf',[7 9 10 10]

[Output1]
Name='tip'
Range=[0 30]
NumMFs=3
MF1='cheap':'trimf',[0 5 10]
MF2='average':'trimf',[10 15 20]
MF3='generous':'trimf',[20 25 30]

[Rules]
1 1, 1 (1) : 2
2 0, 2 (1) : 1
3 2, 3 (1) : 2
)";

std::string replace_line(const std::string& text, int line, const std::string& with) {
  std::istringstream in(text);
  std::ostringstream out;
  std::string s;
  for (int n = 1; std::getline(in, s); ++n) out << (n == line ? with : s) << "\n";
  return out.str();
}

std::string parse_error(const std::string& text) {
  try {
    parse_fis(text);
  } catch (const ParseError& e) {
    return e.what();
  }
  return "(no error)";
}

void check_same_outputs(const FuzzySystem& a, const FuzzySystem& b) {
  std::mt19937_64 rng(3);
  auto wa = a.make_workspace(), wb = b.make_workspace();
  std::vector<double> x(a.num_inputs());
  for (int k = 0; k < 300; ++k) {
    for (std::size_t i = 0; i < x.size(); ++i) {
      std::uniform_real_distribution<double> u(a.input(i).min, a.input(i).max);
      x[i] = u(rng);
    }
    const Interval ia = a.evaluate_interval(x.data(), wa), ib = b.evaluate_interval(x.data(), wb);
    CHECK(ia.lower == ib.lower);  // bit-identical
    CHECK(ia.upper == ib.upper);
  }
}
}  // namespace

TEST_CASE("MATLAB's tipper.fis reads as type-1 and gives 5.5586") {
  const FuzzySystem f = parse_fis(kTipper);
  CHECK_FALSE(f.is_type2());
  auto ws = f.make_workspace();
  const double x[2] = {1, 2};
  CHECK(f.evaluate(x, ws) == doctest::Approx(5.5586).epsilon(1e-4));
  check_same_outputs(f, parse_fis(to_fis(f)));
}

TEST_CASE("round trip of the paper presets and other options is bit-identical") {
  for (int table : {1, 7}) {
    const FuzzySystem p = paper_controller(table);
    const std::string text = to_fis(p);
    const FuzzySystem q = parse_fis(text);
    CHECK(to_fis(q) == text);
    check_same_outputs(p, q);
    CHECK(q.is_type2());
    CHECK(q.name() == p.name());
  }
  FuzzySystem p = paper_controller(7);
  p.set_and_method(AndMethod::Prod);
  p.set_or_method(OrMethod::ProbOr);
  p.set_imp_method(ImpMethod::Prod);
  p.set_agg_method(AggMethod::Sum);
  p.set_type_reduction(TypeReduction::EIASC);
  p.set_num_points(57);
  Rule r = p.rules()[3];
  r.antecedents[0] = -2;
  r.weight = 0.3;
  r.connective = Connective::Or;
  p.add_rule(r);
  const FuzzySystem q = parse_fis(to_fis(p));
  CHECK(q.num_points() == 57);
  CHECK(q.type_reduction() == TypeReduction::EIASC);
  CHECK(q.rules().back().antecedents[0] == -2);
  check_same_outputs(p, q);
  const FuzzySystem t1 = p.to_type1();
  check_same_outputs(t1, parse_fis(to_fis(t1)));
}

TEST_CASE("shipped python/iaofc/data/paper_table{1,7}.fis equal the presets") {
  for (int table : {1, 7}) {
    const std::string path =
        std::string(IAOFC_SOURCE_DIR) + "/python/iaofc/data/paper_table" + std::to_string(table) + ".fis";
    std::ifstream in(path);
    REQUIRE(in.good());
    std::ostringstream s;
    s << in.rdbuf();
    CHECK(s.str() == to_fis(paper_controller(table)));
    check_same_outputs(read_fis(path), paper_controller(table));
  }
}

TEST_CASE("type-2 lines: scalar lag, MATLAB default lower MF, TypeReductionMethod") {
  std::string t = kTipper;
  t = replace_line(t, 3, "Type='mamdanitype2'");
  t = replace_line(t, 18, "MF1='poor':'gaussmf',[1.5 0],[0.9],[0.3]");
  t = replace_line(t, 12, "DefuzzMethod='centroid'\nTypeReductionMethod='ekm'");
  const FuzzySystem f = parse_fis(t);
  CHECK(f.is_type2());
  CHECK(f.type_reduction() == TypeReduction::EKM);
  CHECK(f.input(0).terms[0].mf.scale == 0.9);
  CHECK(f.input(0).terms[0].mf.lag_right == 0.3);
  CHECK(f.input(0).terms[1].mf.lag_left == 0.2);  // no lower groups: default lag 0.2
}

TEST_CASE("malformed .fis: line number and what was expected") {
  CHECK(parse_error(replace_line(kTipper, 19, "MF2='good':'gaussmf',[-1.5 5]")) ==
        "line 19: input 'service', MF 'good': sigma must be > 0, got -1.5");
  CHECK(parse_error(replace_line(kTipper, 19, "MF2='good':'gaussmf',[1.5 5")) ==
        "line 19: expected ']' closing the MF parameters in 'MF2='good':'gaussmf',[1.5 5'");
  CHECK(parse_error(replace_line(kTipper, 19, "MF2='good':'blobmf',[1.5 5]")).rfind("line 19: unknown MF shape 'blobmf'", 0) == 0);
  CHECK(parse_error(replace_line(kTipper, 19, "MF2='good':'gaussmf',[1.5 x]")) ==
        "line 19: expected a finite number in the MF parameters, got 'x'");
  CHECK(parse_error(replace_line(kTipper, 38, "1 1 1, 1 (1) : 2")) == "line 38: expected 2 antecedent indices, got 3");
  CHECK(parse_error(replace_line(kTipper, 38, "1 4, 1 (1) : 2")) == "line 38: rule 1: input 'food' has 2 MFs, got index 4");
  CHECK(parse_error(replace_line(kTipper, 38, "1 1, 1 (1) : 3")) == "line 38: expected connective 1 (AND) or 2 (OR) after ':'");
  CHECK(parse_error(replace_line(kTipper, 38, "1 1 1")).rfind("line 38: expected a rule", 0) == 0);
  CHECK(parse_error(replace_line(kTipper, 7, "NumRules=4")) == "line 7: NumRules=4 but found 3 rule lines");
  CHECK(parse_error(replace_line(kTipper, 17, "NumMFs=4")) == "line 17: NumMFs=4 but 3 MF lines follow");
  CHECK(parse_error(replace_line(kTipper, 3, "Type='fancy'")).rfind("line 3: expected Type", 0) == 0);
  CHECK(parse_error(replace_line(kTipper, 16, "Range=[10 0]")) ==
        "line 16: input 'service': range must be finite with min < max, got [10, 0]");
  CHECK(parse_error(replace_line(kTipper, 14, "[Inptu1]")).rfind("line 14: unknown section [Inptu1]", 0) == 0);
  CHECK(parse_error(replace_line(kTipper, 8, "AndMethod='avg'")).rfind("line 8: unknown AND method 'avg'", 0) == 0);
  // Every MATLAB method is read; a Sugeno method in a Mamdani file, or an unknown one, is not.
  CHECK(parse_error(replace_line(kTipper, 12, "DefuzzMethod='wtaver'")).rfind("line 12: defuzzification method 'wtaver' is for Sugeno", 0) == 0);
  CHECK(parse_error(replace_line(kTipper, 12, "DefuzzMethod='median'")).rfind("line 12: unknown defuzzification method 'median'", 0) == 0);
  CHECK(parse_fis(replace_line(kTipper, 12, "DefuzzMethod='bisector'")).defuzz_method() == DefuzzMethod::Bisector);
  CHECK(parse_error(replace_line(kTipper, 18, "MF1='poor':'gaussmf',[1.5 0],[2],[0.2 0.2]")) ==
        "line 18: input 'service', MF 'poor': lower scale must be in (0, 1], got 2");
  CHECK(parse_error("Name='x'\n").rfind("line 1: expected the [System] section first", 0) == 0);
  // Found by tests/python/test_fuzz_boundaries.py: NumPoints=1000000000 allocated gigabytes
  // per output (the OOM killer ended the interpreter); huge ranges gave inf outputs.
  CHECK(parse_error(replace_line(kTipper, 12, "DefuzzMethod='centroid'\nNumPoints=1000000000")) ==
        "line 13: number of output sample points must be in [2, 1000000], got 1000000000");
  CHECK(parse_error(replace_line(kTipper, 16, "Range=[0 1e308]")) ==
        "line 16: input 'service': range must be within [-1e150, 1e150], got [0, 1e+308]");
  CHECK_THROWS_WITH_AS(read_fis("/nonexistent/x.fis"), "cannot open .fis file '/nonexistent/x.fis'",
                       std::invalid_argument);
  // ParseError is an invalid_argument (Python: ValueError).
  CHECK_THROWS_AS(parse_fis("[System]\nType='mamdani'\n"), std::invalid_argument);
}

TEST_CASE("MF lines are read in order, whatever number their key gives (as MATLAB's readfis)") {
  // The pattern of MathWorks' slcp1.fis: the third MF line is labelled MF2= again.
  const FuzzySystem plain = parse_fis(kTipper);
  const FuzzySystem relabelled = parse_fis(replace_line(kTipper, 20, "MF2='excellent':'gaussmf',[1.5 10]"));
  REQUIRE(relabelled.input(0).terms.size() == 3);
  CHECK(relabelled.input(0).terms[1].name == "good");
  CHECK(relabelled.input(0).terms[2].name == "excellent");
  CHECK(relabelled.input(0).terms[2].mf.params == std::vector<double>{1.5, 10});
  check_same_outputs(plain, relabelled);
  // Lines out of label order: taken in file order too (line 18 is MF 1, line 19 MF 2).
  std::string swapped = replace_line(kTipper, 18, "MF2='poor':'gaussmf',[1.5 0]");
  swapped = replace_line(swapped, 19, "MF1='good':'gaussmf',[1.5 5]");
  check_same_outputs(plain, parse_fis(swapped));
  // The count must still agree with NumMFs.
  CHECK(parse_error(replace_line(kTipper, 20, "")) == "line 17: NumMFs=3 but 2 MF lines follow");
}

TEST_CASE("Sugeno type-2 and type-1 systems round-trip through .fis") {
  FuzzySystem f("sg", SystemType::Sugeno, true);
  f.add_input("x", 0, 1);
  f.add_input("w", -1, 1);
  f.add_output("z", -10, 10);
  f.add_term(VK::Input, 0, "lo", Membership(Shape::LinZ, {0, 1}, 0.8, 0.2, 0.3));
  f.add_term(VK::Input, 0, "hi", Membership(Shape::LinS, {0, 1}, 0.9, 0.1, 0.2));
  f.add_term(VK::Input, 1, "any", Membership(Shape::Gauss, {0.7, 0}, 1, 0.2, 0.2));
  f.add_term(VK::Output, 0, "c", Membership(Shape::Constant, {2}));
  f.add_term(VK::Output, 0, "l", Membership(Shape::Linear, {3, -1, 1}));
  Rule a{{1, 1}, {2}, 1.0, Connective::And}, b{{2, 0}, {1}, 0.7, Connective::And};
  f.add_rule(a);
  f.add_rule(b);
  const std::string text = to_fis(f);
  CHECK(text.find("Type='sugenotype2'") != std::string::npos);
  CHECK(text.find("MF2='l':'linear',[3 -1 1]\n") != std::string::npos);  // outputs: no lower groups
  const FuzzySystem g = parse_fis(text);
  CHECK(g.type() == SystemType::Sugeno);
  check_same_outputs(f, g);
  const FuzzySystem t1 = f.to_type1();
  check_same_outputs(t1, parse_fis(to_fis(t1)));
}

TEST_CASE("MATLAB's format variants read as MATLAB reads them") {
  const FuzzySystem plain = parse_fis(kTipper);
  Workspace wp = plain.make_workspace();
  const double x[2] = {1, 2};
  const double y = plain.evaluate(x, wp);
  CHECK(std::abs(y - 5.5586) < 5e-5);  // MATLAB's documented tipper output
  // Zero padding (older MATLAB), expressions and commas, BOM and CR-only line endings.
  std::string t = replace_line(kTipper, 18, "MF1='poor':'gaussmf',[1.5 0 0 0]");
  t = replace_line(t, 16, "Range=[0, 20/2]");
  t = replace_line(t, 19, "MF2='good':'gaussmf',[3/2 (2+3)*1]");
  std::string cr;
  for (char c : t) cr += c == '\n' ? '\r' : c;
  const FuzzySystem g = parse_fis("\xEF\xBB\xBF" + cr);
  CHECK(g.input(0).terms[0].mf.params.size() == 2);
  CHECK(g.input(0).max == 10.0);
  Workspace wg = g.make_workspace();
  CHECK(g.evaluate(x, wg) == y);
  CHECK(parse_error(replace_line(kTipper, 18, "MF1='poor':'gaussmf',[1.5 0 0 2]"))
            .rfind("line 18: input 'service', MF 'poor': gaussmf takes 2 parameters, got 4", 0) == 0);
  CHECK(parse_error(replace_line(kTipper, 19, "MF2='good':'gaussmf',[1.5 -(5]")) ==
        "line 19: expected ')' in the MF parameters '1.5 -(5'");
  CHECK(parse_error(std::string("\xFF\xFE[") + std::string(1, '\0')).rfind("line 1: the text is UTF-16", 0) == 0);
  CHECK(parse_error(replace_line(kTipper, 15, "Name='caf\xE9'")).rfind("line 15: the text is not valid UTF-8 (byte 0xE9", 0) == 0);
  // An AND rule with only don't-cares fires at its weight (fis.c: the empty minimum is 1).
  std::string d = replace_line(kTipper, 7, "NumRules=4");
  d += "0 0, 2 (0.5) : 1\n";
  const FuzzySystem f = parse_fis(d);
  Workspace wf = f.make_workspace();
  f.evaluate(x, wf);
  CHECK(wf.firing_upper()[3] == 0.5);
  CHECK(wf.firing_lower()[3] == 0.5);
}
