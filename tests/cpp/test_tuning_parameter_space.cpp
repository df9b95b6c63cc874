// ParameterSpace: names, bounds, encode/decode round trip on the paper's Table 1
// controller, decoding always valid, selections and freezing.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "iaofc/fuzzy/presets.hpp"
#include "iaofc/tuning/parameter_space.hpp"

using iaofc::fuzzy::FuzzySystem;
using iaofc::fuzzy::paper_controller;
using iaofc::tuning::ParameterSpace;
using iaofc::tuning::Selection;
using iaofc::tuning::glob_match;

namespace {
int index_of(const ParameterSpace& s, const std::string& name) {
  for (int i = 0; i < s.dim(); ++i)
    if (s.names()[i] == name) return i;
  return -1;
}
}  // namespace

TEST_CASE("glob_match") {
  CHECK(glob_match("*", "a.b.c"));
  CHECK(glob_match("Steer.*", "Steer.No.sigma"));
  CHECK_FALSE(glob_match("Steer.*", "DistanceFront.Low.sigma"));
  CHECK(glob_match("*.sca?e", "Turn.Left.scale"));
  CHECK(glob_match("*.*.lag", "Turn.Left.lag"));
  CHECK_FALSE(glob_match("*.lag", "Turn.Left.lag_left"));
  CHECK(glob_match("a*b*c", "aXXbYYc"));
  CHECK_FALSE(glob_match("a*b*c", "aXXbYY"));
}

TEST_CASE("Table 1: names, counts and bounds") {
  const FuzzySystem t1 = paper_controller(1);
  const ParameterSpace s(t1);
  // 22 MFs (16 input terms + 5 output terms... counted from the system), each: upper params
  // (gauss/sig 2, tri 3) + scale + lag.
  int expected = 0;
  for (const auto& at : t1.mf_locations()) expected += static_cast<int>(t1.mf(at).params.size()) + 2;
  CHECK(s.dim() == expected);
  CHECK(index_of(s, "DistanceFront.Low.sigma") == 0);
  CHECK(index_of(s, "DistanceFront.Low.c") == 1);
  CHECK(index_of(s, "DistanceFront.Low.scale") == 2);
  CHECK(index_of(s, "DistanceFront.Low.lag") == 3);
  CHECK(index_of(s, "Turn.Left.b") >= 0);
  CHECK(index_of(s, "Steer.MoreRight.sigma") >= 0);
  for (int i = 0; i < s.dim(); ++i) {
    CHECK(s.lower()[i] < s.upper()[i]);
  }
  // The scale is bounded away from 0 and by 1; the lag below 1.
  const int sc = index_of(s, "Steer.No.scale"), lg = index_of(s, "Steer.No.lag");
  CHECK(s.lower()[sc] > 0.0);
  CHECK(s.upper()[sc] == 1.0);
  CHECK(s.lower()[lg] == 0.0);
  CHECK(s.upper()[lg] < 1.0);
  // A sigmoid keeps its direction: falling AngleGoal.MoreNegative has negative slope bounds.
  const int a = index_of(s, "AngleGoal.MoreNegative.a");
  CHECK(s.upper()[a] < 0.0);
  CHECK(s.lower()[index_of(s, "AngleGoal.MorePositive.a")] > 0.0);
}

TEST_CASE("Table 1 encodes inside the box and decodes back exactly") {
  const FuzzySystem t1 = paper_controller(1);
  const ParameterSpace s(t1);
  const auto x = s.encode(t1);
  for (int i = 0; i < s.dim(); ++i) {
    INFO(s.names()[i]);
    CHECK(x[i] >= s.lower()[i]);
    CHECK(x[i] <= s.upper()[i]);
  }
  const FuzzySystem d = s.decode(x.data());
  for (const auto& at : t1.mf_locations()) {
    const auto &m0 = t1.mf(at), &m1 = d.mf(at);
    CHECK(m0.params == m1.params);
    CHECK(m0.scale == m1.scale);
    CHECK(m0.lag_left == m1.lag_left);
    CHECK(m0.lag_right == m1.lag_right);
  }
  // Same outputs on random inputs.
  auto w0 = t1.make_workspace(), w1 = d.make_workspace();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u01(0, 1), u11(-1, 1);
  for (int k = 0; k < 50; ++k) {
    const double in[6] = {u01(rng), u01(rng), u01(rng), u11(rng), u11(rng), u01(rng)};
    CHECK(t1.evaluate(in, w0) == d.evaluate(in, w1));
  }
}

TEST_CASE("any vector decodes to a valid system (feet sorted, widths positive, lower MF valid)") {
  const FuzzySystem t1 = paper_controller(1);
  const ParameterSpace s(t1);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> wild(0.0, 50.0);
  FuzzySystem into = t1;
  for (int k = 0; k < 300; ++k) {
    Eigen::VectorXd x(s.dim());
    for (int i = 0; i < s.dim(); ++i) {
      const double r = std::uniform_real_distribution<double>(0, 1)(rng);
      x[i] = k % 3 == 0 ? wild(rng) : s.lower()[i] + r * (s.upper()[i] - s.lower()[i]);
    }
    if (k == 7) x[0] = std::nan("");
    if (k == 8) x[1] = INFINITY;
    REQUIRE_NOTHROW(s.decode_into(x.data(), into));
    REQUIRE_NOTHROW(into.validate());
    const auto r = s.repair(x.data());
    for (int i = 0; i < s.dim(); ++i) {
      CHECK(r[i] >= s.lower()[i]);
      CHECK(r[i] <= s.upper()[i]);
    }
  }
  // The triangle with all feet equal gets a non-zero width.
  Eigen::VectorXd x = s.encode(t1);
  x[index_of(s, "Turn.Left.a")] = 0.1;
  x[index_of(s, "Turn.Left.b")] = 0.1;
  x[index_of(s, "Turn.Left.c")] = 0.1;
  const FuzzySystem d = s.decode(x.data());
  const int turn = d.find_input("Turn");
  const auto& mf = d.input(turn).terms[0].mf;
  CHECK(mf.params[0] < mf.params[2]);
  CHECK(mf.params[0] <= mf.params[1]);
  CHECK(mf.params[1] <= mf.params[2]);
  // Reversed feet are sorted.
  x[index_of(s, "Turn.Left.a")] = 0.5;
  x[index_of(s, "Turn.Left.b")] = -0.5;
  x[index_of(s, "Turn.Left.c")] = 0.0;
  const FuzzySystem d2 = s.decode(x.data());
  const auto& mf2 = d2.input(turn).terms[0].mf;
  CHECK(mf2.params == std::vector<double>{-0.5, 0.0, 0.5});
}

TEST_CASE("selections and freezing") {
  const FuzzySystem t1 = paper_controller(1);
  const ParameterSpace all(t1);
  const ParameterSpace lower(t1, Selection::parse("lower"));
  const ParameterSpace upper(t1, Selection::parse("upper"));
  CHECK(lower.dim() + upper.dim() == all.dim());
  for (const auto& n : lower.names())
    CHECK((glob_match("*.scale", n) || glob_match("*.lag", n)));
  const ParameterSpace out(t1, Selection::parse("outputs"));
  for (const auto& n : out.names()) CHECK(glob_match("Steer.*", n));
  CHECK(out.dim() == 5 * 4);
  const ParameterSpace out_lower(t1, Selection::parse("lower,outputs"));
  CHECK(out_lower.dim() == 5 * 2);
  const ParameterSpace frozen(t1, Selection::parse("all", {"Steer.*", "*.lag"}));
  for (const auto& n : frozen.names()) {
    CHECK_FALSE(glob_match("Steer.*", n));
    CHECK_FALSE(glob_match("*.lag", n));
  }
  // Frozen parameters keep the base's values whatever x says.
  Eigen::VectorXd x = frozen.lower();
  const FuzzySystem d = frozen.decode(x.data());
  const int steer = d.find_output("Steer");
  CHECK(d.output(steer).terms[1].mf.params == t1.output(steer).terms[1].mf.params);
  CHECK(d.input(0).terms[0].mf.lag_left == t1.input(0).terms[0].mf.lag_left);
  CHECK(d.input(0).terms[0].mf.params[0] == frozen.lower()[0]);

  const ParameterSpace split(t1, Selection::parse("lower", {}, true));
  CHECK(split.dim() == lower.dim() + 22);
  CHECK_THROWS_AS(ParameterSpace(t1, Selection::parse("all", {"Nope.*"})), std::invalid_argument);
  CHECK_THROWS_AS(ParameterSpace(t1, Selection::parse("Nope.*")), std::invalid_argument);
  CHECK_THROWS_AS(ParameterSpace(t1, Selection::parse("all", {"*"})), std::invalid_argument);
  CHECK_THROWS_AS(Selection::parse(" , "), std::invalid_argument);
}

TEST_CASE("type-1 systems have no lower-MF parameters; a foreign system is rejected") {
  const FuzzySystem t1 = paper_controller(1).to_type1();
  const ParameterSpace s(t1);
  for (const auto& n : s.names()) {
    CHECK_FALSE(glob_match("*.scale", n));
    CHECK_FALSE(glob_match("*.lag", n));
  }
  FuzzySystem other("x");
  other.add_input("a", 0, 1);
  CHECK_THROWS_AS(ParameterSpace(paper_controller(1)).encode(other), std::invalid_argument);
}

TEST_CASE("radius narrows the search box around the base, decoding keeps the full bounds") {
  const FuzzySystem t1 = paper_controller(1);
  const ParameterSpace full(t1);
  const ParameterSpace near(t1, Selection::parse("all", {}, false, 0.1));
  REQUIRE(near.dim() == full.dim());
  const auto x0 = near.encode(t1);
  for (int i = 0; i < near.dim(); ++i) {
    INFO(near.names()[i]);
    const double w = full.upper()[i] - full.lower()[i];
    CHECK(near.lower()[i] == std::max(full.lower()[i], x0[i] - 0.1 * w));
    CHECK(near.upper()[i] == std::min(full.upper()[i], x0[i] + 0.1 * w));
    CHECK(near.hard_lower()[i] == full.lower()[i]);
    CHECK(near.hard_upper()[i] == full.upper()[i]);
    CHECK(near.lower()[i] <= x0[i]);
    CHECK(x0[i] <= near.upper()[i]);
  }
  // Outside the search box but inside the full bounds: decoded as given, not clipped to the box.
  Eigen::VectorXd x = x0;
  x[0] = full.upper()[0];
  CHECK(near.repair(x.data())[0] == full.upper()[0]);
  CHECK_THROWS_AS(Selection::parse("all", {}, false, 1.5), std::invalid_argument);
}
