// The common floor (cpp/iaofc/core/): built with the fuzzy tests, the one layer every build has.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "iaofc/core/first_error.hpp"
#include "iaofc/core/number_text.hpp"
#include "iaofc/core/pi.hpp"
#include "iaofc/core/threads.hpp"

using namespace iaofc;

TEST_CASE("core: pi and the degree are the nearest doubles") {
  CHECK(core::kPi == std::acos(-1.0));
  CHECK(core::kDeg * 180.0 == core::kPi);
  CHECK(std::abs(std::sin(30 * core::kDeg) - 0.5) < 1e-15);
}

TEST_CASE("core: number_text writes ostream's short form") {
  CHECK(core::number_text(0.05) == "0.05");
  CHECK(core::number_text(-1) == "-1");
  CHECK(core::number_text(1e300) == "1e+300");
  CHECK(core::number_text(0.123456789) == "0.123457");
  CHECK(core::number_text(std::numeric_limits<double>::quiet_NaN()) == "nan");
  CHECK(core::number_text(-HUGE_VAL) == "-inf");
  CHECK(core::number_text(-0.2, core::kRoundTripDigits) == "-0.20000000000000001");
  // 17 digits read back to the same double.
  for (double x : {0.1, 1.0 / 3.0, 2.0 / 3.0 * 1e-300, 123456.789e10})
    CHECK(std::stod(core::number_text(x, core::kRoundTripDigits)) == x);
}

TEST_CASE("core: the thread limit") { CHECK(core::kMaxThreads == 1024); }

TEST_CASE("core: FirstError keeps one exception of many threads") {
  core::FirstError errors;
  CHECK_FALSE(errors.failed());
  CHECK(errors.run([] {}));
  CHECK_NOTHROW(errors.rethrow());
  std::vector<std::thread> threads;
  std::vector<int> ok(8, -1);
  for (int t = 0; t < 8; ++t)
    threads.emplace_back([&, t] {
      ok[t] = errors.run([t] {
        if (t % 2) throw std::invalid_argument("thread " + std::to_string(t));
      });
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < 8; ++t) CHECK(ok[t] == (t % 2 == 0));
  CHECK(errors.failed());
  std::string what;
  try {
    errors.rethrow();
  } catch (const std::invalid_argument& e) {
    what = e.what();
  }
  // The one kept is one of those thrown, and it stays the same.
  CHECK((what == "thread 1" || what == "thread 3" || what == "thread 5" || what == "thread 7"));
  try {
    throw std::runtime_error("later");
  } catch (...) {
    errors.capture();
  }
  CHECK_THROWS_WITH_AS(errors.rethrow(), what.c_str(), std::invalid_argument);
}
