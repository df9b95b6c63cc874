// The shape table (kShapeTable) against MATLAB's documented shapes, written out here by hand.
#include <doctest/doctest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "iaofc/fuzzy/membership.hpp"

using namespace iaofc::fuzzy;

namespace {
struct Documented {
  const char* name;
  std::vector<std::string> params;  // MATLAB's parameter names and order
  bool ordered;                     // MATLAB requires the parameters sorted
};
// From the toolbox's *mf help pages (linear: a1..an, c).
const std::vector<Documented> kMatlab = {
    {"gaussmf", {"sigma", "c"}, false},       {"gauss2mf", {"sigma1", "c1", "sigma2", "c2"}, false},
    {"gbellmf", {"a", "b", "c"}, false},      {"trimf", {"a", "b", "c"}, true},
    {"trapmf", {"a", "b", "c", "d"}, true},   {"sigmf", {"a", "c"}, false},
    {"dsigmf", {"a1", "c1", "a2", "c2"}, false}, {"psigmf", {"a1", "c1", "a2", "c2"}, false},
    {"smf", {"a", "b"}, true},                {"zmf", {"a", "b"}, true},
    {"pimf", {"a", "b", "c", "d"}, true},     {"linsmf", {"a", "b"}, true},
    {"linzmf", {"a", "b"}, true},             {"constant", {"c"}, false},
};
}  // namespace

TEST_CASE("the shape table lists MATLAB's shapes with their parameters") {
  REQUIRE(kNumShapes == kMatlab.size() + 1);  // + linear
  for (std::size_t i = 0; i < kMatlab.size(); ++i) {
    const ShapeInfo& s = kShapeTable[i];
    CAPTURE(s.name);
    CHECK(std::string(s.name) == kMatlab[i].name);
    CHECK(parse_shape(s.name) == s.shape);
    CHECK(&shape_info(s.shape) == &s);
    REQUIRE(s.num_params == kMatlab[i].params.size());
    CHECK(shape_param_count(s.shape, 5) == s.num_params);
    for (std::size_t k = 0; k < s.num_params; ++k) CHECK(s.param_names[k] == kMatlab[i].params[k]);
    CHECK((s.ordered_feet == (kMatlab[i].ordered ? s.num_params : 0)));
  }
  const ShapeInfo& lin = shape_info(Shape::Linear);
  CHECK(std::string(lin.name) == "linear");
  CHECK(lin.num_params == 0);
  CHECK(shape_param_count(Shape::Linear, 3) == 4);
}

TEST_CASE("roles: widths, gbellmf's exponent, sigmoid slopes, the rest positions") {
  const ShapeInfo& gbell = shape_info(Shape::GBell);
  CHECK(gbell.roles[0] == ParamRole::Width);
  CHECK(gbell.roles[1] == ParamRole::Exponent);
  CHECK(gbell.roles[2] == ParamRole::Position);
  CHECK(shape_info(Shape::Gauss2).roles[2] == ParamRole::Width);
  CHECK(shape_info(Shape::DSig).roles[2] == ParamRole::Slope);
  CHECK(shape_info(Shape::Sig).roles[0] == ParamRole::Slope);
  for (const ShapeInfo& s : kShapeTable)
    for (std::size_t k = 0; k < s.num_params; ++k) {
      CAPTURE(s.name);
      CAPTURE(k);
      const std::string n = s.param_names[k];
      const bool position = n[0] == 'c' || s.ordered_feet > 0;  // centres and feet
      CHECK((s.roles[k] == ParamRole::Position) == position);
    }
  CHECK(std::string(param_role_name(ParamRole::Slope)) == "slope");
}

TEST_CASE("MATLAB's default lower MF: lag 0.2 for function-valued shapes, none for Sugeno terms") {
  for (const ShapeInfo& s : kShapeTable) {
    CAPTURE(s.name);
    const bool sugeno = s.shape == Shape::Constant || s.shape == Shape::Linear;
    CHECK(s.sugeno == sugeno);
    CHECK(is_sugeno_shape(s.shape) == sugeno);
    CHECK(s.default_lag == (sugeno ? 0.0 : 0.2));
  }
}

TEST_CASE("validation takes the ordered feet and their names from the table") {
  auto error_of = [](Shape shape, std::vector<double> p) -> std::string {
    try {
      Membership(shape, std::move(p)).validate("input 'X', MF 'A'");
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  CHECK(error_of(Shape::Trap, {0, 1, 3, 2}) ==
        "input 'X', MF 'A': trapmf parameters must satisfy a <= b <= c <= d, got 3 > 2");
  CHECK(error_of(Shape::LinZ, {2, 1}) == "input 'X', MF 'A': linzmf parameters must satisfy a <= b, got 2 > 1");
  CHECK(error_of(Shape::Pi, {0, 1, 2, 3}).empty());
  CHECK(error_of(Shape::DSig, {5, 3, 5, 1}).empty());  // centres in any order
  CHECK(error_of(Shape::Gauss2, {1, 3, 1, 1}).empty());
  try {
    parse_shape("blobmf");
    FAIL("no exception");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()) ==
          "unknown MF shape 'blobmf' (expected gaussmf, gauss2mf, gbellmf, trimf, trapmf, sigmf, dsigmf, "
          "psigmf, smf, zmf, pimf, linsmf, linzmf, constant, linear)");
  }
}
