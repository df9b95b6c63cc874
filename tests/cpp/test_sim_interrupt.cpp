// core::Interrupt in run_batch (issue 20.12): a stop is seen inside running episodes on every
// thread, leaves the parallel region as core::Interrupted (never std::terminate), and a call
// that is not stopped gives the results of a call without an Interrupt, bit for bit.
#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "iaofc/core/interrupt.hpp"
#include "iaofc/fuzzy/presets.hpp"
#include "iaofc/sim/batch.hpp"
#include "iaofc/sim/fuzzy_controller.hpp"
#include "sim_test_controllers.hpp"

using namespace iaofc::sim;
using iaofc::core::Interrupt;
using iaofc::core::Interrupted;

namespace {
Map open_map() {
  Map m;
  m.name = "open";
  m.obstacles.push_back(Shape::circle({150, 170}, 30));
  return m;
}
}  // namespace

TEST_CASE("an Interrupt stops long episodes on every thread; without a stop nothing changes") {
  test::Constant still(0.0, 0.0);  // never arrives: every episode runs max_steps
  const std::vector<const Controller*> ctrls{&still};
  EpisodeOptions o;
  o.clearance = false;

  SUBCASE("not stopped: the same results as without an Interrupt") {
    // the paper's controller with sensor noise: every seed its own path
    const FuzzyController fc(iaofc::fuzzy::paper_controller(1));
    const std::vector<const Controller*> fuzzy{&fc};
    o.noise.sigma = 0.05;
    const auto jobs = batch_jobs(1, 1, {1, 2, 3, 4});
    const auto plain = run_batch({open_map()}, fuzzy, jobs, o, 2);
    int checks = 0;
    Interrupt never([&] { ++checks; }, std::chrono::nanoseconds(0));
    const Interrupt::Scope scope(never);
    for (int threads : {1, 2}) {
      const auto polled = run_batch({open_map()}, fuzzy, jobs, o, threads);
      REQUIRE(polled.size() == plain.size());
      for (std::size_t k = 0; k < plain.size(); ++k) {
        CHECK(polled[k].steps == plain[k].steps);
        CHECK(polled[k].final_pose.x == plain[k].final_pose.x);
        CHECK(polled[k].path_length == plain[k].path_length);
        CHECK(polled[k].cost == plain[k].cost);
      }
      if (threads == 1) CHECK(checks > 0);  // the calling thread checked inside its episodes
    }
    CHECK(plain[0].outcome == Outcome::Goal);
    CHECK(plain[0].path_length != plain[1].path_length);
  }

  SUBCASE("stopped by the check on the calling thread: its exception comes back, all threads stop") {
    o.max_steps = 100000000;  // minutes per episode unless stopped
    const auto jobs = batch_jobs(1, 1, {1, 2, 3, 4});
    const auto t0 = std::chrono::steady_clock::now();
    Interrupt stop([&] {
      if (std::chrono::steady_clock::now() - t0 > std::chrono::milliseconds(100)) throw std::domain_error("ctrl-c");
    }, std::chrono::milliseconds(10));
    const Interrupt::Scope scope(stop);
    bool interrupted = false;
    try {
      run_batch({open_map()}, ctrls, jobs, o, 2);
    } catch (const Interrupted&) {
      interrupted = true;
      CHECK_THROWS_AS(stop.rethrow_cause(), std::domain_error);
    }
    CHECK(interrupted);
    CHECK(stop.requested());
  }

  SUBCASE("request() from another thread stops it too") {
    o.max_steps = 100000000;
    const auto jobs = batch_jobs(1, 1, {1, 2, 3});
    Interrupt stop({});
    const Interrupt::Scope scope(stop);
    std::thread requester([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      stop.request();
    });
    CHECK_THROWS_AS(run_batch({open_map()}, ctrls, jobs, o, 2), Interrupted);
    requester.join();
    stop.rethrow_cause();  // no cause: nothing to rethrow
  }
}

TEST_CASE("Interrupt::current is the innermost scope of this thread only") {
  CHECK(Interrupt::current() == nullptr);
  Interrupt a({}), b({});
  {
    const Interrupt::Scope sa(a);
    CHECK(Interrupt::current() == &a);
    {
      const Interrupt::Scope sb(b);
      CHECK(Interrupt::current() == &b);
      Interrupt* elsewhere = &a;
      std::thread([&] { elsewhere = Interrupt::current(); }).join();
      CHECK(elsewhere == nullptr);
    }
    CHECK(Interrupt::current() == &a);
  }
  CHECK(Interrupt::current() == nullptr);
}
