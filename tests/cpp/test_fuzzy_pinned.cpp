// The paper's presets evaluate bit for bit as recorded: a hash of every intermediate and final
// result (firing intervals, aggregated curves, KM and exact intervals, type-1 outputs) over
// 20,000+ random and edge inputs. Recorded before the engine's fast paths of issue 22 item 3
// (main cc4e4a2); a change to evaluation order that moves any bit fails here.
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
