// Membership functions: hand-computed values, the lower-MF formula, validation.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "iaofc/fuzzy/membership.hpp"

using namespace iaofc::fuzzy;

namespace {
Membership mf(Shape s, std::vector<double> p, double scale = 1, double ll = 0, double lr = 0) {
  return Membership(s, std::move(p), scale, ll, lr);
}
std::string error_of(const Membership& m) {
  try {
    m.validate("input 'X', MF 'A'");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("upper MFs match hand-computed MATLAB values") {
  CHECK(mf(Shape::Gauss, {2, 5}).upper(7) == doctest::Approx(std::exp(-0.5)));
  CHECK(mf(Shape::Gauss2, {1, 3, 2, 6}).upper(4.5) == 1.0);
  CHECK(mf(Shape::Gauss2, {1, 3, 2, 6}).upper(2) == doctest::Approx(std::exp(-0.5)));
  CHECK(mf(Shape::Gauss2, {1, 3, 2, 6}).upper(8) == doctest::Approx(std::exp(-0.5)));
  CHECK(mf(Shape::GBell, {2, 4, 6}).upper(8) == doctest::Approx(0.5));
  CHECK(mf(Shape::GBell, {2, 4, 6}).upper(6) == 1.0);
  CHECK(mf(Shape::Tri, {3, 6, 8}).upper(4.5) == doctest::Approx(0.5));
  CHECK(mf(Shape::Tri, {3, 6, 8}).upper(7.5) == doctest::Approx(0.25));
  CHECK(mf(Shape::Tri, {3, 6, 8}).upper(9) == 0.0);
  CHECK(mf(Shape::Trap, {1, 5, 7, 8}).upper(3) == doctest::Approx(0.5));
  CHECK(mf(Shape::Trap, {1, 5, 7, 8}).upper(6) == 1.0);
  CHECK(mf(Shape::Trap, {1, 5, 7, 8}).upper(7.5) == doctest::Approx(0.5));
  CHECK(mf(Shape::Sig, {2, 4}).upper(4) == doctest::Approx(0.5));
  CHECK(mf(Shape::Sig, {2, 4}).upper(5) == doctest::Approx(1 / (1 + std::exp(-2.0))));
  CHECK(mf(Shape::DSig, {5, 2, 5, 7}).upper(4.5) ==
        doctest::Approx(1 / (1 + std::exp(-12.5)) - 1 / (1 + std::exp(12.5))));
  CHECK(mf(Shape::PSig, {2, 3, -5, 8}).upper(3) == doctest::Approx(0.5 / (1 + std::exp(-25.0))));
  CHECK(mf(Shape::S, {1, 8}).upper(2.75) == doctest::Approx(2 * 0.25 * 0.25));
  CHECK(mf(Shape::S, {1, 8}).upper(6.25) == doctest::Approx(1 - 2 * 0.25 * 0.25));
  CHECK(mf(Shape::Z, {1, 8}).upper(2.75) == doctest::Approx(1 - 2 * 0.25 * 0.25));
  CHECK(mf(Shape::Pi, {1, 4, 5, 10}).upper(4.5) == 1.0);
  CHECK(mf(Shape::Pi, {1, 4, 5, 10}).upper(2.5) == doctest::Approx(0.5));
  CHECK(mf(Shape::LinS, {4, 6}).upper(5.5) == doctest::Approx(0.75));
  CHECK(mf(Shape::LinZ, {4, 6}).upper(5.5) == doctest::Approx(0.25));
  CHECK(mf(Shape::LinS, {4, 6}).upper(3) == 0.0);
  CHECK(mf(Shape::LinZ, {4, 6}).upper(7) == 0.0);
}

TEST_CASE("parameters at the magnitude bound give finite memberships for any finite input") {
  const double M = kMaxMagnitude, big = 1.7976931348623157e308;
  const std::vector<Membership> mfs = {
      mf(Shape::Sig, {0, M}), mf(Shape::Sig, {M, -M}), mf(Shape::Tri, {-M, M * 0.5, M}),
      mf(Shape::Trap, {-M, -M, M, M}), mf(Shape::S, {-M, M}), mf(Shape::Z, {-M, M}),
      mf(Shape::Pi, {-M, 0, 0, M}), mf(Shape::GBell, {1e-300, M, -M}), mf(Shape::Gauss, {1e-300, M}),
      mf(Shape::LinS, {-M, M}), mf(Shape::LinZ, {-M, M}), mf(Shape::DSig, {M, -M, -M, M}),
      mf(Shape::Gauss2, {1e-300, -M, M, M}), mf(Shape::PSig, {M, M, -M, -M})};
  for (const Membership& m : mfs) {
    REQUIRE(error_of(m).empty());
    for (double x : {-big, -M, -1.0, 0.0, 1.0, M, big}) {
      const double u = m.upper(x), l = m.lower(x);
      CHECK(std::isfinite(u));
      CHECK(std::isfinite(l));
      CHECK(u >= 0.0);
      CHECK(u <= 1.0);
    }
  }
}

TEST_CASE("lower trimf is the same triangle with feet moved inward and scaled") {
  // Spec example: trimf [5 7 9], lag 0.3, scale 0.8 -> LMF = 0.8 trimf [5.6 7 8.4].
  const Membership m = mf(Shape::Tri, {5, 7, 9}, 0.8, 0.3, 0.3);
  const Membership ref = mf(Shape::Tri, {5.6, 7, 8.4});
  for (double x = 4.0; x <= 10.0; x += 0.01) CHECK(m.lower(x) == doctest::Approx(0.8 * ref.upper(x)).epsilon(1e-12));
}

TEST_CASE("lag sides: left lag left of the core, right lag right of it") {
  const Membership g = mf(Shape::Gauss, {1, 0}, 0.9, 0.1, 0.5);
  const double u = std::exp(-0.5);
  CHECK(g.lower(-1) == doctest::Approx(0.9 * (u - 0.1) / 0.9));
  CHECK(g.lower(1) == doctest::Approx(0.9 * (u - 0.5) / 0.5));
  CHECK(g.lower(0) == doctest::Approx(0.9));
  CHECK(g.lower(5) == 0.0);  // upper below the lag: lower is 0
  // Rising sigmoid: everything is left of the core; falling: right.
  const Membership rise = mf(Shape::Sig, {3, 0}, 1, 0.2, 0.6);
  const Membership fall = mf(Shape::Sig, {-3, 0}, 1, 0.2, 0.6);
  CHECK(rise.lower(0.5) == doctest::Approx((rise.upper(0.5) - 0.2) / 0.8));
  CHECK(fall.lower(-0.5) == doctest::Approx((fall.upper(-0.5) - 0.6) / 0.4));
  // Type-1 case: lower == upper.
  const Membership t1 = mf(Shape::Trap, {0, 1, 2, 4});
  CHECK(t1.is_type1());
  for (double x = -1; x < 5; x += 0.1) CHECK(t1.lower(x) == t1.upper(x));
}

TEST_CASE("invalid parameters are rejected with the MF and the value named") {
  CHECK(error_of(mf(Shape::Gauss, {-1, 0})) == "input 'X', MF 'A': sigma must be > 0, got -1");
  CHECK(error_of(mf(Shape::Gauss, {0, 0})).find("sigma must be > 0") != std::string::npos);
  CHECK(error_of(mf(Shape::Gauss, {1})).find("gaussmf takes 2 parameters, got 1") != std::string::npos);
  CHECK(error_of(mf(Shape::Tri, {3, 1, 4})).find("a <= b <= c") != std::string::npos);
  CHECK(error_of(mf(Shape::Trap, {0, 1, 3, 2})).find("a <= b <= c <= d") != std::string::npos);
  CHECK(error_of(mf(Shape::Gauss, {1, NAN})).find("must be finite") != std::string::npos);
  CHECK(error_of(mf(Shape::Gauss, {1, 0}, 0.0)).find("scale must be in (0, 1], got 0") != std::string::npos);
  CHECK(error_of(mf(Shape::Gauss, {1, 0}, 1.5)).find("scale") != std::string::npos);
  CHECK(error_of(mf(Shape::Gauss, {1, 0}, 1, 1.0, 0)).find("lag must be in [0, 1), got 1") != std::string::npos);
  CHECK(error_of(mf(Shape::Gauss, {1, 0}, 1, 0, -0.1)).find("lag") != std::string::npos);
  CHECK(error_of(mf(Shape::GBell, {0, 1, 0})).find("non-zero") != std::string::npos);
  CHECK(error_of(mf(Shape::Gauss, {1, 0}, 1, 0.2, 0.2)).empty());
  // Finite but huge parameters would give NaN for huge finite inputs (sigmf: 0 * (x - c) with
  // x - c = -inf; trimf: inf / inf): refused (found by tests/python/test_fuzz_boundaries.py).
  CHECK(error_of(mf(Shape::Sig, {0, 1e308})) ==
        "input 'X', MF 'A': parameter 2 must be within [-1e150, 1e150], got 1e+308");
  CHECK(error_of(mf(Shape::Tri, {-1e151, 0, 1})).find("parameter 1 must be within") != std::string::npos);
  CHECK(error_of(mf(Shape::Sig, {0, kMaxMagnitude})).empty());
  CHECK_THROWS_AS(parse_shape("blob"), std::invalid_argument);
  CHECK(parse_shape("psigmf") == Shape::PSig);
  CHECK(std::string(shape_name(Shape::LinZ)) == "linzmf");
}
