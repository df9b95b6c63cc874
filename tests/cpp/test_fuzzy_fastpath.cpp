// The fast evaluation paths: the SIMD max/min aggregation kernels (baseline and AVX2 must
// agree bit for bit with each other and with a plain loop) and KM's direct switch-point
// search on the output grid (must equal the exact reducer).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "iaofc/core/cpu.hpp"
#include "iaofc/fuzzy/aggregate.hpp"
#include "iaofc/fuzzy/fuzzy.hpp"

using namespace iaofc::fuzzy;

TEST_CASE("max/min aggregation kernels: baseline == AVX2 == plain loop, 0 to 14 items") {
  if (!detail::aggregate_max_min_available()) return;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u01(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    // Up to 8 items are unrolled, more take the loop: both, and 0 items.
    const std::size_t stride = 8 * (1 + rng() % 20), curves = 1 + rng() % 10;
    const std::size_t items = rng() % 15;
    std::vector<double> SU(curves * stride), SL(curves * stride), Y(stride);
    for (std::size_t i = 0; i < SU.size(); ++i) {
      SU[i] = u01(rng) < 0.2 ? 0.0 : u01(rng);
      SL[i] = SU[i] * (u01(rng) < 0.3 ? 0.0 : u01(rng));
    }
    for (std::size_t j = 0; j < stride; ++j) Y[j] = -1.0 + 2.0 * u01(rng);
    std::vector<int> curve(items);
    std::vector<double> flo(items), fup(items);
    for (std::size_t q = 0; q < items; ++q) {
      curve[q] = static_cast<int>(rng() % curves);
      fup[q] = u01(rng);
      flo[q] = fup[q] * u01(rng);
    }
    std::vector<double> AL(stride), AU(stride), bs(stride / 2), AL2(stride), AU2(stride), bs2(stride / 2);
    const Sums tot = detail::aggregate_max_min_baseline({stride, items, curve.data(), flo.data(), fup.data(),
                                                         SL.data(), SU.data(), Y.data(), AL.data(), AU.data(),
                                                         bs.data()});
    for (std::size_t j = 0; j < stride; ++j) {
      double l = 0, u = 0;
      for (std::size_t q = 0; q < items; ++q) {
        l = std::max(l, std::min(flo[q], SL[curve[q] * stride + j]));
        u = std::max(u, std::min(fup[q], SU[curve[q] * stride + j]));
      }
      REQUIRE(AL[j] == l);
      REQUIRE(AU[j] == u);
    }
    for (std::size_t b = 0; b < stride / 8; ++b) {
      double s[4] = {0, 0, 0, 0};
      for (std::size_t j = 8 * b; j < 8 * b + 8; ++j) {
        s[0] += Y[j] * AL[j];
        s[1] += AL[j];
        s[2] += Y[j] * AU[j];
        s[3] += AU[j];
      }
      for (int c = 0; c < 4; ++c) CHECK(std::abs(bs[4 * b + c] - s[c]) <= 1e-14);
    }
    Sums seq;  // the totals are the block sums added in block order, exactly
    for (std::size_t b = 0; b < stride / 8; ++b) {
      seq.xl += bs[4 * b];
      seq.l += bs[4 * b + 1];
      seq.xu += bs[4 * b + 2];
      seq.u += bs[4 * b + 3];
    }
    CHECK(tot.xl == seq.xl);
    CHECK(tot.l == seq.l);
    CHECK(tot.xu == seq.xu);
    CHECK(tot.u == seq.u);
    if (!iaofc::core::cpu_has_avx2()) continue;
    const Sums tot2 = detail::aggregate_max_min_avx2({stride, items, curve.data(), flo.data(), fup.data(),
                                                      SL.data(), SU.data(), Y.data(), AL2.data(), AU2.data(),
                                                      bs2.data()});
    CHECK((tot2.xl == tot.xl && tot2.l == tot.l && tot2.xu == tot.xu && tot2.u == tot.u));
    CHECK(AL == AL2);
    CHECK(AU == AU2);
    CHECK(bs == bs2);
  }
}

namespace {
// A random min/max Mamdani system: gauss/sig/tri inputs, tri/trap/gauss outputs (so the
// aggregates have exact zero stretches), NOT antecedents and consequents, OR rules, weights,
// large lags (lower aggregate often zero), a random grid size.
FuzzySystem random_system(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0, 1);
  FuzzySystem f("r", SystemType::Mamdani, true);
  const int ni = 1 + static_cast<int>(rng() % 3);
  for (int i = 0; i < ni; ++i) {
    f.add_input("i" + std::to_string(i), 0, 1);
    const int nt = 1 + static_cast<int>(rng() % 3);
    for (int t = 0; t < nt; ++t) {
      const double c = u01(rng), w = 0.05 + 0.4 * u01(rng);
      const double lag = u01(rng) < 0.5 ? 0.2 : 0.95 * u01(rng), scale = 0.2 + 0.8 * u01(rng);
      const int kind = static_cast<int>(rng() % 3);
      Membership m = kind == 0   ? Membership(Shape::Gauss, {w, c}, scale, lag, lag)
                     : kind == 1 ? Membership(Shape::Sig, {u01(rng) < 0.5 ? 20.0 : -20.0, c}, scale, lag, lag)
                                 : Membership(Shape::Tri, {c - w, c, c + w}, scale, lag, lag);
      f.add_term(VariableKind::Input, i, "t" + std::to_string(t), m);
    }
  }
  f.add_output("y", -1, 1);
  const int no = 1 + static_cast<int>(rng() % 4);
  for (int t = 0; t < no; ++t) {
    const double c = -1 + 2 * u01(rng), w = 0.05 + 0.5 * u01(rng);
    const double lag = u01(rng) < 0.3 ? 0.0 : 0.9 * u01(rng), scale = 0.3 + 0.7 * u01(rng);
    const int kind = static_cast<int>(rng() % 3);
    Membership m = kind == 0   ? Membership(Shape::Tri, {c - w, c, c + w}, scale, lag, lag)
                   : kind == 1 ? Membership(Shape::Trap, {c - w, c - w / 3, c + w / 3, c + w}, scale, lag, lag)
                               : Membership(Shape::Gauss, {w / 3, c}, scale, lag, lag);
    f.add_term(VariableKind::Output, 0, "o" + std::to_string(t), m);
  }
  const int nr = 1 + static_cast<int>(rng() % 8);
  for (int r = 0; r < nr; ++r) {
    Rule rule;
    for (int i = 0; i < ni; ++i) {
      const int n = static_cast<int>(f.input(i).terms.size());
      int a = static_cast<int>(rng() % (n + 1));
      if (a && u01(rng) < 0.2) a = -a;
      rule.antecedents.push_back(a);
    }
    int c = 1 + static_cast<int>(rng() % no);
    if (u01(rng) < 0.15) c = -c;
    rule.consequents = {c};
    rule.weight = u01(rng) < 0.7 ? 1.0 : u01(rng);
    rule.connective = u01(rng) < 0.3 ? Connective::Or : Connective::And;
    f.add_rule(rule);
  }
  f.set_num_points(2 + static_cast<int>(rng() % 300));
  return f;
}
}  // namespace

TEST_CASE("KM on the output grid equals the exact reducer (random systems, paper presets)") {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u01(0, 1);
  for (int trial = 0; trial < 300; ++trial) {
    FuzzySystem f = random_system(rng);
    Workspace ws = f.make_workspace();
    std::vector<double> x(f.num_inputs());
    for (int e = 0; e < 30; ++e) {
      for (double& v : x) v = -0.1 + 1.2 * u01(rng);
      Interval km, ex;
      f.evaluate_interval(x.data(), &km, ws, TypeReduction::KarnikMendel);
      const bool none = ws.no_rule_fired(0);
      f.evaluate_interval(x.data(), &ex, ws, TypeReduction::Exact);
      INFO("trial " << trial << " eval " << e);
      CHECK(none == ws.no_rule_fired(0));
      CHECK(std::abs(km.lower - ex.lower) <= 1e-12);
      CHECK(std::abs(km.upper - ex.upper) <= 1e-12);
    }
  }
  for (int table : {1, 7}) {
    FuzzySystem f = paper_controller(table);
    Workspace ws = f.make_workspace();
    for (int e = 0; e < 20000; ++e) {
      double x[6];
      for (int i = 0; i < 6; ++i) x[i] = (i == 3 || i == 4) ? -1.2 + 2.4 * u01(rng) : -0.2 + 1.4 * u01(rng);
      Interval km, ex;
      f.evaluate_interval(x, &km, ws, TypeReduction::KarnikMendel);
      f.evaluate_interval(x, &ex, ws, TypeReduction::Exact);
      CHECK(std::abs(km.lower - ex.lower) <= 1e-12);
      CHECK(std::abs(km.upper - ex.upper) <= 1e-12);
    }
  }
}
