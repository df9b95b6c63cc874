// The paper's presets evaluate bit for bit as recorded: a hash of every intermediate and final
// result (firing intervals, aggregated curves, KM and exact intervals, type-1 outputs) over
// 20,000+ random and edge inputs (5,000+ for the variants with other operators and rule forms).
// Recorded with the sources of main cc4e4a2, before the engine's fast paths of issue 22 item 3;
// a change to evaluation order that moves any bit fails here.
#include <doctest/doctest.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "iaofc/fuzzy/fuzzy.hpp"

using namespace iaofc::fuzzy;

namespace {
struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void add(double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, 8);
    for (int i = 0; i < 8; ++i) {
      h ^= (b >> (8 * i)) & 0xff;
      h *= 1099511628211ull;
    }
  }
};

// Random inputs over and beyond the ranges, then edge inputs: each input at its range ends,
// 0, -0, far outside, and at every parameter of its MFs (Gaussian centres, sigmoid
// midpoints, triangle vertices), the others random.
std::vector<std::vector<double>> inputs_for(const FuzzySystem& f, std::uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  const std::size_t ni = f.num_inputs();
  auto random_row = [&] {
    std::vector<double> x(ni);
    for (std::size_t i = 0; i < ni; ++i) {
      const double lo = f.input(int(i)).min, hi = f.input(int(i)).max, w = hi - lo;
      x[i] = lo - 0.2 * w + 1.4 * w * u01(rng);
    }
    return x;
  };
  std::vector<std::vector<double>> rows;
  for (int e = 0; e < n; ++e) rows.push_back(random_row());
  for (std::size_t i = 0; i < ni; ++i) {
    const Variable& v = f.input(int(i));
    std::vector<double> edges = {v.min, v.max, 0.0, -0.0, v.min - 1e3, v.max + 1e3, 1e300, -1e300};
    for (const Term& t : v.terms)
      for (double p : t.mf.params) edges.push_back(p);
    for (double e : edges)
      for (int k = 0; k < 3; ++k) {
        auto x = random_row();
        x[i] = e;
        rows.push_back(x);
      }
  }
  return rows;
}

std::uint64_t hash_run(const FuzzySystem& f, const std::vector<std::vector<double>>& rows) {
  Fnv h;
  Workspace ws = f.make_workspace();
  const std::size_t no = f.num_outputs(), n = ws.num_points();
  std::vector<Interval> y(no);
  for (std::size_t e = 0; e < rows.size(); ++e) {
    f.evaluate_interval(rows[e].data(), y.data(), ws, TypeReduction::KarnikMendel);
    for (const Interval& v : y) {
      h.add(v.lower);
      h.add(v.upper);
    }
    for (std::size_t o = 0; o < no; ++o) {
      h.add(ws.no_rule_fired(int(o)) ? 1.0 : 0.0);
      for (std::size_t j = 0; j < n; ++j) {
        h.add(ws.aggregate_lower(int(o))[j]);
        h.add(ws.aggregate_upper(int(o))[j]);
      }
    }
    for (double v : ws.firing_lower()) h.add(v);
    for (double v : ws.firing_upper()) h.add(v);
    if (e % 10 == 0) {  // the generic reducer on the same aggregate
      f.evaluate_interval(rows[e].data(), y.data(), ws, TypeReduction::Exact);
      for (const Interval& v : y) {
        h.add(v.lower);
        h.add(v.upper);
      }
    }
  }
  return h.h;
}
}  // namespace

namespace {
// The presets under the other paths: NOT antecedents, OR rules, weights, negated consequents
// (min/max rows with every flag off); product AND and probabilistic OR (generic firing);
// product implication with sum aggregation (generic aggregation).
FuzzySystem variant(int table, int kind) {
  FuzzySystem f = paper_controller(table);
  if (kind == 0) {
    std::vector<Rule> rules = f.rules();
    for (std::size_t k = 0; k < rules.size(); ++k) {
      if (k % 3 == 0)
        for (int& a : rules[k].antecedents) a = -a;
      if (k % 4 == 1) rules[k].connective = Connective::Or;
      if (k % 5 == 2) rules[k].weight = 0.37;
      if (k % 7 == 3) rules[k].consequents[0] = -rules[k].consequents[0];
    }
    f.set_rules(rules);
  } else if (kind == 1) {
    f.set_and_method(AndMethod::Prod);
    f.set_or_method(OrMethod::ProbOr);
  } else {
    f.set_imp_method(ImpMethod::Prod);
    f.set_agg_method(AggMethod::Sum);
  }
  return f;
}
}  // namespace

TEST_CASE("paper presets under NOT/OR/weights, prod/probor, prod/sum: hashed equal to the recorded ones") {
  const std::uint64_t expected[2][3] = {
      {11278973830531308517ull, 15462738644069992881ull, 13124608778511702971ull},
      {7834929474337996282ull, 2459139128683686393ull, 14217082436828028922ull}};
  for (int ti = 0; ti < 2; ++ti)
    for (int kind = 0; kind < 3; ++kind) {
      const int table = ti == 0 ? 1 : 7;
      const FuzzySystem f = variant(table, kind);
      const auto rows = inputs_for(f, 2000 + 10 * table + kind, 5000);
      const std::uint64_t got = hash_run(f, rows);
      INFO("table " << table << " variant " << kind << ": " << got);
      CHECK(got == expected[ti][kind]);
    }
}

TEST_CASE("paper presets: outputs and intermediates hashed equal to the recorded ones") {
  struct Case {
    int table;
    bool type1;
    std::uint64_t expected;
  };
  const Case cases[] = {
      {1, false, 9591133816950294791ull},
      {7, false, 13872513005447868795ull},
      {1, true, 16246857709974119135ull},
      {7, true, 14181650005391935043ull},
  };
  for (const Case& c : cases) {
    const FuzzySystem p = paper_controller(c.table);
    const FuzzySystem f = c.type1 ? p.to_type1() : p;
    const auto rows = inputs_for(f, 1000 + c.table, 20000);
    const std::uint64_t got = hash_run(f, rows);
    INFO("table " << c.table << (c.type1 ? " type-1" : " type-2") << ": " << got << " over "
                  << rows.size() << " inputs");
    CHECK(got == c.expected);
  }
}

namespace {
// The same system built from scratch, term by term and rule by rule (no set_mf history).
FuzzySystem rebuilt(const FuzzySystem& f) {
  FuzzySystem g(f.name(), f.type(), f.is_type2());
  for (const Variable& v : f.inputs()) {
    const int i = g.add_input(v.name, v.min, v.max);
    for (const Term& t : v.terms) g.add_term(VariableKind::Input, i, t.name, t.mf);
  }
  for (const Variable& v : f.outputs()) {
    const int o = g.add_output(v.name, v.min, v.max);
    for (const Term& t : v.terms) g.add_term(VariableKind::Output, o, t.name, t.mf);
  }
  g.set_rules(f.rules());
  g.set_and_method(f.and_method());
  g.set_or_method(f.or_method());
  g.set_imp_method(f.imp_method());
  g.set_agg_method(f.agg_method());
  g.set_num_points(f.num_points());
  return g;
}
}  // namespace

TEST_CASE("set_mf keeps the compiled plan equal to a fresh build (same-kind and kind-changing MFs)") {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u01(0, 1);
  FuzzySystem f = paper_controller(7);
  Workspace ws = f.make_workspace();
  for (int step = 0; step < 60; ++step) {
    // An input MF: Gaussian, sigmoid or triangle, asymmetric lags now and then; an output MF too.
    const int i = static_cast<int>(rng() % f.num_inputs());
    const int t = static_cast<int>(rng() % f.input(i).terms.size());
    const double c = u01(rng), w = 0.05 + 0.3 * u01(rng), ll = 0.6 * u01(rng);
    const double lr = u01(rng) < 0.5 ? ll : 0.6 * u01(rng), sc = 0.3 + 0.7 * u01(rng);
    const int kind = static_cast<int>(rng() % 3);
    if (kind == 0) {
      const double p[2] = {w, c};
      f.set_mf({VariableKind::Input, i, t}, Shape::Gauss, p, 2, sc, ll, lr);
    } else if (kind == 1) {
      const double p[2] = {u01(rng) < 0.5 ? 25.0 : -25.0, c};
      f.set_mf({VariableKind::Input, i, t}, Shape::Sig, p, 2, sc, ll, lr);
    } else {
      f.set_mf({VariableKind::Input, i, t}, Membership(Shape::Tri, {c - w, c, c + w}, sc, ll, lr));
    }
    const int ot = static_cast<int>(rng() % f.output(0).terms.size());
    const double op[2] = {0.05 + 0.2 * u01(rng), -1 + 2 * u01(rng)};
    f.set_mf({VariableKind::Output, 0, ot}, Shape::Gauss, op, 2, sc, ll, ll);
    if (!f.fits(ws)) ws = f.make_workspace();
    const FuzzySystem g = rebuilt(f);
    Workspace wg = g.make_workspace();
    for (int e = 0; e < 50; ++e) {
      double x[6];
      for (int k = 0; k < 6; ++k) x[k] = (k == 3 || k == 4) ? -1.2 + 2.4 * u01(rng) : -0.2 + 1.4 * u01(rng);
      Interval a, b;
      f.evaluate_interval(x, &a, ws, TypeReduction::KarnikMendel);
      g.evaluate_interval(x, &b, wg, TypeReduction::KarnikMendel);
      INFO("step " << step << " eval " << e);
      REQUIRE(ws.firing_lower() == wg.firing_lower());
      REQUIRE(ws.firing_upper() == wg.firing_upper());
      REQUIRE(std::memcmp(&a, &b, sizeof a) == 0);
    }
  }
}
