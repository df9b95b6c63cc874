// FuzzySystem: inference semantics, type-1 special case, edge cases, tuning access, batch.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "iaofc/fuzzy/batch_evaluator.hpp"
#include "iaofc/fuzzy/fuzzy_system.hpp"
#include "iaofc/fuzzy/presets.hpp"

using namespace iaofc::fuzzy;
using VK = VariableKind;

namespace {
Rule rule(std::vector<int> a, std::vector<int> c, double w = 1, Connective k = Connective::And) {
  Rule r;
  r.antecedents = std::move(a);
  r.consequents = std::move(c);
  r.weight = w;
  r.connective = k;
  return r;
}

// MATLAB's tipper example, as a type-1 Mamdani system.
FuzzySystem tipper() {
  FuzzySystem f("tipper", SystemType::Mamdani, false);
  f.add_input("service", 0, 10);
  f.add_input("food", 0, 10);
  f.add_output("tip", 0, 30);
  f.add_term(VK::Input, 0, "poor", Membership(Shape::Gauss, {1.5, 0}));
  f.add_term(VK::Input, 0, "good", Membership(Shape::Gauss, {1.5, 5}));
  f.add_term(VK::Input, 0, "excellent", Membership(Shape::Gauss, {1.5, 10}));
  f.add_term(VK::Input, 1, "rancid", Membership(Shape::Trap, {0, 0, 1, 3}));
  f.add_term(VK::Input, 1, "delicious", Membership(Shape::Trap, {7, 9, 10, 10}));
  f.add_term(VK::Output, 0, "cheap", Membership(Shape::Tri, {0, 5, 10}));
  f.add_term(VK::Output, 0, "average", Membership(Shape::Tri, {10, 15, 20}));
  f.add_term(VK::Output, 0, "generous", Membership(Shape::Tri, {20, 25, 30}));
  f.add_rule(rule({1, 1}, {1}, 1, Connective::Or));
  f.add_rule(rule({2, 0}, {2}));
  f.add_rule(rule({3, 2}, {3}, 1, Connective::Or));
  return f;
}

// Independent re-implementation of the type-1 Mamdani pipeline for the tipper.
double tipper_reference(double service, double food) {
  auto g = [](double x, double s, double c) { return std::exp(-(x - c) * (x - c) / (2 * s * s)); };
  auto trap = [](double x, double a, double b, double c, double d) {
    double l = b > a ? (x - a) / (b - a) : (x >= a ? 1.0 : 0.0);
    double r = d > c ? (d - x) / (d - c) : (x <= d ? 1.0 : 0.0);
    return std::max(0.0, std::min({l, 1.0, r}));
  };
  auto tri = [](double x, double a, double b, double c) {
    return std::max(0.0, std::min((x - a) / (b - a), (c - x) / (c - b)));
  };
  const double f1 = std::max(g(service, 1.5, 0), trap(food, 0, 0, 1, 3));
  const double f2 = g(service, 1.5, 5);
  const double f3 = std::max(g(service, 1.5, 10), trap(food, 7, 9, 10, 10));
  double a = 0, b = 0;
  for (int j = 0; j < 101; ++j) {
    const double y = 30.0 * j / 100;
    const double m = std::max({std::min(f1, tri(y, 0, 5, 10)), std::min(f2, tri(y, 10, 15, 20)),
                               std::min(f3, tri(y, 20, 25, 30))});
    a += y * m;
    b += m;
  }
  return a / b;
}

FuzzySystem small_it2(double lag, double scale) {
  FuzzySystem f("small", SystemType::Mamdani, true);
  f.add_input("x", -1, 1);
  f.add_output("y", -1, 1);
  f.add_term(VK::Input, 0, "neg", Membership(Shape::Gauss, {0.4, -0.5}, scale, lag, lag));
  f.add_term(VK::Input, 0, "pos", Membership(Shape::Gauss, {0.4, 0.5}, scale, lag, lag));
  f.add_term(VK::Output, 0, "left", Membership(Shape::Gauss, {0.3, -0.5}, scale, lag, lag));
  f.add_term(VK::Output, 0, "right", Membership(Shape::Gauss, {0.3, 0.5}, scale, lag, lag));
  f.add_rule(rule({1}, {1}));
  f.add_rule(rule({2}, {2}));
  return f;
}
}  // namespace

TEST_CASE("MATLAB tipper: service 1, food 2 gives 5.5586") {
  const FuzzySystem f = tipper();
  auto ws = f.make_workspace();
  const double x[2] = {1, 2};
  CHECK(f.evaluate(x, ws) == doctest::Approx(5.5586).epsilon(1e-4));
  for (double s = 0; s <= 10; s += 0.7)
    for (double food = 0; food <= 10; food += 0.9) {
      const double xx[2] = {s, food};
      CHECK(f.evaluate(xx, ws) == doctest::Approx(tipper_reference(s, food)).epsilon(1e-12));
    }
}

TEST_CASE("type-2 with lag 0 and scale 1 equals the type-1 discrete centroid") {
  FuzzySystem t2("t2", SystemType::Mamdani, true);
  const FuzzySystem t1 = tipper();
  t2.add_input("service", 0, 10);
  t2.add_input("food", 0, 10);
  t2.add_output("tip", 0, 30);
  for (int i = 0; i < 2; ++i)
    for (const auto& t : t1.input(i).terms) t2.add_term(VK::Input, i, t.name, t.mf);
  for (const auto& t : t1.output(0).terms) t2.add_term(VK::Output, 0, t.name, t.mf);
  t2.set_rules(t1.rules());
  auto w1 = t1.make_workspace();
  auto w2 = t2.make_workspace();
  for (TypeReduction m : {TypeReduction::KarnikMendel, TypeReduction::EKM, TypeReduction::IASC,
                          TypeReduction::EIASC, TypeReduction::Exact, TypeReduction::NieTan})
    for (double s = 0; s <= 10; s += 1.3) {
      const double x[2] = {s, 10 - s};
      double y1, y2;
      t1.evaluate(x, &y1, w1);
      t2.evaluate(x, &y2, w2, m);
      CHECK(y2 == doctest::Approx(y1).epsilon(1e-12));
    }
}

TEST_CASE("no rule fired: middle of the output range and a flag") {
  FuzzySystem f("nf", SystemType::Mamdani, true);
  f.add_input("x", 0, 10);
  f.add_output("y", 2, 6);
  f.add_term(VK::Input, 0, "a", Membership(Shape::Tri, {0, 1, 2}, 1, 0.2, 0.2));
  f.add_term(VK::Output, 0, "b", Membership(Shape::Tri, {2, 3, 4}, 1, 0.2, 0.2));
  f.add_rule(rule({1}, {1}));
  auto ws = f.make_workspace();
  const double far = 8, near = 1;
  CHECK(f.evaluate(&far, ws) == 4.0);
  CHECK(ws.no_rule_fired(0));
  CHECK(f.evaluate(&near, ws) == doctest::Approx(3.0));
  CHECK_FALSE(ws.no_rule_fired(0));
  // Type-1 too.
  const FuzzySystem t1 = f.to_type1();
  auto w1 = t1.make_workspace();
  CHECK(t1.evaluate(&far, w1) == 4.0);
  CHECK(w1.no_rule_fired(0));
}

TEST_CASE("lower aggregate zero: y_l and y_r are the ends of the upper support") {
  // Input membership 0.1 < lag 0.5: the lower firing is 0, the upper 0.1.
  FuzzySystem f("al0", SystemType::Mamdani, true);
  f.add_input("x", 0, 1);
  f.add_output("y", 0, 1);
  f.add_term(VK::Input, 0, "a", Membership(Shape::Tri, {0, 1, 2}, 1, 0.5, 0.5));
  f.add_term(VK::Output, 0, "b", Membership(Shape::Tri, {0.2, 0.5, 0.8}, 1, 0.2, 0.2));
  f.add_rule(rule({1}, {1}));
  auto ws = f.make_workspace();
  const double x = 0.1;
  const Interval iv = f.evaluate_interval(&x, ws);
  CHECK(ws.firing_lower()[0] == 0.0);
  CHECK(ws.firing_upper()[0] == doctest::Approx(0.1));
  CHECK(iv.lower == doctest::Approx(0.21));  // first grid point inside (0.2, 0.8)
  CHECK(iv.upper == doctest::Approx(0.79));
}

TEST_CASE("operators, weights, NOT, don't care") {
  FuzzySystem f("ops", SystemType::Mamdani, true);
  f.add_input("a", 0, 1);
  f.add_input("b", 0, 1);
  f.add_output("y", 0, 1);
  f.add_term(VK::Input, 0, "hi", Membership(Shape::LinS, {0, 1}, 0.8, 0.25, 0.25));
  f.add_term(VK::Input, 1, "hi", Membership(Shape::LinS, {0, 1}, 1, 0, 0));
  f.add_term(VK::Output, 0, "o", Membership(Shape::Tri, {0, 0.5, 1}, 1, 0, 0));
  f.add_rule(rule({1, 1}, {1}, 0.5));
  f.add_rule(rule({-1, 0}, {1}, 1, Connective::Or));
  auto ws = f.make_workspace();
  const double x[2] = {0.6, 0.3};
  f.evaluate(x, ws);
  const double u = 0.6, l = 0.8 * (0.6 - 0.25) / 0.75;
  CHECK(ws.firing_upper()[0] == doctest::Approx(0.5 * std::min(u, 0.3)));
  CHECK(ws.firing_lower()[0] == doctest::Approx(0.5 * std::min(l, 0.3)));
  CHECK(ws.firing_upper()[1] == doctest::Approx(1 - l));
  CHECK(ws.firing_lower()[1] == doctest::Approx(1 - u));
  f.set_and_method(AndMethod::Prod);
  f.evaluate(x, ws);
  CHECK(ws.firing_upper()[0] == doctest::Approx(0.5 * u * 0.3));
  CHECK(ws.firing_lower()[0] == doctest::Approx(0.5 * l * 0.3));
  // Every aggregation/implication combination: the grouped fast path must equal the
  // per-rule definition, computed here directly.
  for (AggMethod agg : {AggMethod::Max, AggMethod::Sum, AggMethod::ProbOr})
    for (ImpMethod imp : {ImpMethod::Min, ImpMethod::Prod}) {
      f.set_agg_method(agg);
      f.set_imp_method(imp);
      f.evaluate(x, ws);
      const double* su = f.sampled_upper(0, 0);
      const double* sl = f.sampled_lower(0, 0);
      for (std::size_t j = 0; j < 101; ++j) {
        double U = 0, L = 0;
        for (int r = 0; r < 2; ++r) {
          const double cu = imp == ImpMethod::Min ? std::min(ws.firing_upper()[r], su[j]) : ws.firing_upper()[r] * su[j];
          const double cl = imp == ImpMethod::Min ? std::min(ws.firing_lower()[r], sl[j]) : ws.firing_lower()[r] * sl[j];
          if (agg == AggMethod::Max) { U = std::max(U, cu); L = std::max(L, cl); }
          else if (agg == AggMethod::Sum) { U += cu; L += cl; }
          else { U = U + cu - U * cu; L = L + cl - L * cl; }
        }
        CHECK(ws.aggregate_upper(0)[j] == doctest::Approx(U).epsilon(1e-14));
        CHECK(ws.aggregate_lower(0)[j] == doctest::Approx(L).epsilon(1e-14));
      }
    }
}

TEST_CASE("invariants: y_l <= y_r; more lag / less scale never narrows; mirror symmetry") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const FuzzySystem a = small_it2(0.1, 1.0), b = small_it2(0.4, 1.0), c = small_it2(0.4, 0.6);
  auto wa = a.make_workspace(), wb = b.make_workspace(), wc = c.make_workspace();
  for (int k = 0; k < 200; ++k) {
    const double x = u(rng);
    const Interval ia = a.evaluate_interval(&x, wa), ib = b.evaluate_interval(&x, wb),
                   ic = c.evaluate_interval(&x, wc);
    CHECK(ia.lower <= ia.upper);
    CHECK(ib.lower <= ia.lower + 1e-12);
    CHECK(ib.upper >= ia.upper - 1e-12);
    CHECK(ic.lower <= ib.lower + 1e-12);
    CHECK(ic.upper >= ib.upper - 1e-12);
    const double mx = -x;
    const Interval im = a.evaluate_interval(&mx, wa);
    CHECK(im.lower == doctest::Approx(-ia.upper).epsilon(1e-12));
    CHECK(im.upper == doctest::Approx(-ia.lower).epsilon(1e-12));
  }
}

TEST_CASE("paper controller: structure, sensible steering, batch == single") {
  const FuzzySystem p1 = paper_controller(1);
  CHECK(p1.num_inputs() == 6);
  CHECK(p1.num_outputs() == 1);
  CHECK(p1.num_rules() == 25);
  CHECK(p1.input(5).terms.size() == 3);  // DistanceGoal Low printed twice: one MF
  CHECK(p1.rules()[18].antecedents == std::vector<int>{0, 0, 0, 3, 0, 2});  // rule "129" = 19
  CHECK(p1.mf_locations().size() == 22);
  CHECK_THROWS_AS(paper_controller(3), std::invalid_argument);
  auto ws = p1.make_workspace();
  // Goal to the left (negative AngleGoal), no obstacles: steer left (negative).
  const double left[6] = {1, 1, 1, -0.3, 0, 0.05};
  const double right[6] = {1, 1, 1, 0.3, 0, 0.05};
  CHECK(p1.evaluate(left, ws) < -0.1);
  CHECK(p1.evaluate(right, ws) > 0.1);
  const FuzzySystem p7 = paper_controller(7);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u01(0, 1);
  const std::size_t n = 257;
  std::vector<double> X(n * 6), y(n), yl(n), yr(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int j = 0; j < 6; ++j) X[i * 6 + j] = (j == 3 || j == 4) ? 2 * u01(rng) - 1 : u01(rng);
  for (const FuzzySystem* f : {&p1, &p7}) {
    evaluate_batch(*f, X.data(), n, y.data());
    evaluate_batch_interval(*f, X.data(), n, yl.data(), yr.data(), TypeReduction::EKM);
    auto w = f->make_workspace();
    for (std::size_t i = 0; i < n; ++i) {
      CHECK(y[i] == f->evaluate(X.data() + i * 6, w));
      const Interval iv = f->evaluate_interval(X.data() + i * 6, w);
      CHECK(std::abs(yl[i] - iv.lower) <= 1e-12);
      CHECK(std::abs(yr[i] - iv.upper) <= 1e-12);
    }
  }
  X[7] = NAN;
  CHECK_THROWS_WITH_AS(evaluate_batch(p1, X.data(), n, y.data()),
                       "input 'DistanceFrontLeft' must be finite, got nan", std::invalid_argument);
}

TEST_CASE("to_type1 keeps rules, zeroes lags; copies are independent") {
  const FuzzySystem p = paper_controller(7);
  const FuzzySystem t = p.to_type1();
  CHECK_FALSE(t.is_type2());
  CHECK(t.rules().size() == 25);
  for (const auto& at : t.mf_locations()) {
    CHECK(t.mf(at).is_type1());
    CHECK(t.mf(at).params == p.mf(at).params);
  }
  FuzzySystem q = p;
  q.set_mf({VK::Output, 0, 0}, Shape::Gauss, std::vector<double>{0.1, -0.5}.data(), 2, 1, 0.2, 0.2);
  CHECK(p.mf({VK::Output, 0, 0}).params[0] == 0.03);
}

TEST_CASE("set_mf: validated, atomic, allocation-free, refreshes the cached samples") {
  FuzzySystem f = paper_controller(1);
  const MfLocation at{VK::Output, 0, 1};
  const double* before = f.mf(at).params.data();
  const double* samples = f.sampled_upper(0, 1);
  const double p[2] = {0.2, 0.1};
  f.set_mf(at, Shape::Gauss, p, 2, 0.9, 0.3, 0.4);
  CHECK(f.mf(at).params.data() == before);    // same storage, no reallocation
  CHECK(f.sampled_upper(0, 1) == samples);
  CHECK(samples[50] == doctest::Approx(std::exp(-0.5 * 0.25)));  // grid point y = 0
  CHECK(f.sampled_lower(0, 1)[50] == doctest::Approx(0.9 * (std::exp(-0.125) - 0.3) / 0.7));
  const double bad[2] = {-0.2, 0.1};
  CHECK_THROWS_WITH_AS(f.set_mf(at, Shape::Gauss, bad, 2, 1, 0.2, 0.2),
                       "output 'Steer', MF 'No': sigma must be > 0, got -0.20000000000000001",
                       std::invalid_argument);
  CHECK(f.mf(at).params[0] == 0.2);  // unchanged after the failed set
  CHECK(f.mf(at).lag_right == 0.4);
  CHECK_THROWS_AS(f.set_mf(at, Shape::Gauss, p, 2, 1, 1.2, 0.2), std::invalid_argument);
  CHECK_THROWS_AS(f.set_mf({VK::Input, 9, 0}, Shape::Gauss, p, 2, 1, 0.2, 0.2), std::invalid_argument);
  // A different parameter count is allowed (the shape changes).
  const double tri[3] = {-0.5, 0, 0.5};
  f.set_mf(at, Shape::Tri, tri, 3, 1, 0.2, 0.2);
  CHECK(f.sampled_upper(0, 1)[50] == 1.0);
}

TEST_CASE("building errors name the item") {
  FuzzySystem f("e", SystemType::Mamdani, true);
  CHECK_THROWS_WITH(f.add_input("x", 1, 0), "input 'x': range must be finite with min < max, got [1, 0]");
  f.add_input("x", 0, 1);
  CHECK_THROWS_WITH(f.add_input("x", 0, 1), "input 'x' already exists");
  f.add_output("y", 0, 1);
  f.add_term(VK::Input, 0, "a", Membership(Shape::Gauss, {0.1, 0}, 1, 0.2, 0.2));
  f.add_term(VK::Output, 0, "b", Membership(Shape::Gauss, {0.1, 0}, 1, 0.2, 0.2));
  CHECK_THROWS_WITH(f.add_term(VK::Input, 0, "c", Membership(Shape::Tri, {0, 2, 1})),
                    doctest::Contains("input 'x', MF 'c': trimf parameters must satisfy a <= b <= c"));
  CHECK_THROWS_WITH(f.add_rule(rule({2}, {1})), "rule 1: input 'x' has 1 MFs, got index 2");
  CHECK_THROWS_WITH(f.add_rule(rule({1, 1}, {1})), doctest::Contains("needs 1 antecedents"));
  CHECK_THROWS_WITH(f.add_rule(rule({1}, {1}, 1.5)), doctest::Contains("weight must be in [0, 1]"));
  FuzzySystem t1("t1", SystemType::Mamdani, false);
  t1.add_input("x", 0, 1);
  CHECK_THROWS_WITH(t1.add_term(VK::Input, 0, "a", Membership(Shape::Gauss, {0.1, 0}, 1, 0.2, 0.2)),
                    doctest::Contains("type-1 system needs scale 1 and lag 0"));
  CHECK_THROWS_AS(f.set_num_points(1), std::invalid_argument);
  // Found by tests/python/test_fuzz_boundaries.py: a range whose ends overflow the centroid
  // sums gave inf / NaN outputs; a huge grid exhausted memory (the OOM killer ended Python).
  CHECK_THROWS_WITH(f.add_output("huge", -1e308, 1e308),
                    "output 'huge': range must be within [-1e150, 1e150], got [-1e+308, 1e+308]");
  CHECK_THROWS_WITH(f.set_range(VK::Input, 0, 0, 1e151), doctest::Contains("range must be within"));
  CHECK_THROWS_WITH(f.set_num_points(1000000000),
                    "number of output sample points must be in [2, 1000000], got 1000000000");
  CHECK(f.num_points() == 101);
  // A workspace from before a structural change is refused, not misused.
  auto ws = f.make_workspace();
  f.add_rule(rule({1}, {1}));
  const double x = 0.1;
  CHECK_THROWS_WITH(f.evaluate(&x, ws), doctest::Contains("workspace does not match"));
}

TEST_CASE("batch thread counts libgomp could not create are refused") {
  const FuzzySystem f = paper_controller(1);
  std::vector<double> X(6 * 100, 0.5), y(100);
  CHECK_THROWS_WITH_AS(evaluate_batch(f, X.data(), 100, y.data(), TypeReduction::KarnikMendel, 100000),
                       "num_threads must be at most 1024, got 100000", std::invalid_argument);
  std::vector<double> ya(100);
  evaluate_batch(f, X.data(), 100, ya.data(), TypeReduction::KarnikMendel, 1);
  evaluate_batch(f, X.data(), 100, y.data(), TypeReduction::KarnikMendel, 16);
  CHECK(y == ya);
}

TEST_CASE("ranges and parameters at the magnitude bound evaluate to finite outputs") {
  const double M = kMaxMagnitude;
  for (bool type2 : {true, false}) {
    FuzzySystem f("big", SystemType::Mamdani, type2);
    f.add_input("x", -M, M);
    f.add_output("y", -M, M);
    const double lag = type2 ? 0.2 : 0.0;
    f.add_term(VK::Input, 0, "a", Membership(Shape::Sig, {0, M}, 1, lag, lag));
    f.add_term(VK::Input, 0, "b", Membership(Shape::Tri, {-M, 0, M}, 1, lag, lag));
    f.add_term(VK::Output, 0, "lo", Membership(Shape::Gauss, {M, -M}, 1, lag, lag));
    f.add_term(VK::Output, 0, "hi", Membership(Shape::Trap, {0, M / 2, M, M}, 1, lag, lag));
    f.add_rule(rule({1}, {1}));
    f.add_rule(rule({2}, {2}));
    auto ws = f.make_workspace();
    for (double x : {-1.7e308, -M, 0.0, 1.0, M, 1.7e308})
      for (TypeReduction tr : {TypeReduction::KarnikMendel, TypeReduction::Exact, TypeReduction::NieTan}) {
        f.set_type_reduction(tr);
        const double y = f.evaluate(&x, ws);
        CHECK(std::isfinite(y));
        CHECK(y >= -M);
        CHECK(y <= M);
      }
  }
}

TEST_CASE("Sugeno type-2: constant and linear consequents") {
  FuzzySystem f("sg", SystemType::Sugeno, true);
  f.add_input("x", 0, 1);
  f.add_output("z", -10, 10);
  // Found by tests/python/test_fuzz_boundaries.py: a consequent's lower-MF scale was accepted,
  // ignored, and lost by to_fis (the .fis round trip differed). Now refused.
  CHECK_THROWS_WITH(f.add_term(VK::Output, 0, "c", Membership(Shape::Constant, {1}, 0.5)),
                    doctest::Contains("output 'z', MF 'c': Sugeno consequents have no lower MF"));
  CHECK_THROWS_AS(f.add_term(VK::Output, 0, "c", Membership(Shape::Constant, {1}, 1, 0.2, 0.2)),
                  std::invalid_argument);
  f.add_term(VK::Input, 0, "lo", Membership(Shape::LinZ, {0, 1}, 0.8, 0.2, 0.2));
  f.add_term(VK::Input, 0, "hi", Membership(Shape::LinS, {0, 1}, 0.8, 0.2, 0.2));
  f.add_term(VK::Output, 0, "c", Membership(Shape::Constant, {2}));
  f.add_term(VK::Output, 0, "l", Membership(Shape::Linear, {3, 1}));  // z = 3x + 1
  CHECK_THROWS_AS(f.add_term(VK::Output, 0, "g", Membership(Shape::Gauss, {1, 0})), std::invalid_argument);
  f.add_rule(rule({1}, {2}));
  f.add_rule(rule({2}, {1}));
  auto ws = f.make_workspace();
  const double x = 0.7;
  const Interval iv = f.evaluate_interval(&x, ws);
  // Points sorted: z1 = 2 (rule 2, firing hi), z2 = 3.1 (rule 1, firing lo).
  const double ul = 0.3, ll = 0.8 * (0.3 - 0.2) / 0.8, uh = 0.7, lh = 0.8 * (0.7 - 0.2) / 0.8;
  const double yl = (2 * uh + 3.1 * ll) / (uh + ll), yr = (2 * lh + 3.1 * ul) / (lh + ul);
  CHECK(iv.lower == doctest::Approx(yl));
  CHECK(iv.upper == doctest::Approx(yr));
  const FuzzySystem t1 = f.to_type1();
  auto w1 = t1.make_workspace();
  CHECK(t1.evaluate(&x, w1) == doctest::Approx((3.1 * 0.3 + 2 * 0.7) / 1.0));
}
