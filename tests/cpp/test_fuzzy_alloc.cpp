// Hot paths allocate nothing: evaluation with a workspace, and set_mf with an unchanged
// parameter count. Counted by replacing the global operator new in this test binary.
#include <doctest/doctest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "iaofc/fuzzy/batch_evaluator.hpp"
#include "iaofc/fuzzy/presets.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace iaofc::fuzzy;

namespace {
template <class F>
long allocations_during(F&& f) {
  g_allocations = 0;
  g_counting = true;
  f();
  g_counting = false;
  return g_allocations.load();
}
}  // namespace

TEST_CASE("evaluation and same-size set_mf allocate nothing") {
  FuzzySystem p = paper_controller(7);
  Workspace ws = p.make_workspace();
  const double x[6] = {0.3, 0.2, 0.9, 0.1, 0.5, 0.4};
  double y = 0;
  Interval iv{};
  const long eval = allocations_during([&] {
    for (int k = 0; k < 100; ++k) {
      y += p.evaluate(x, ws);
      for (TypeReduction m : {TypeReduction::KarnikMendel, TypeReduction::EKM, TypeReduction::IASC,
                              TypeReduction::EIASC, TypeReduction::Exact, TypeReduction::NieTan})
        p.evaluate_interval(x, &iv, ws, m);
    }
  });
  CHECK(eval == 0);
  const double gauss[2] = {0.05, 0.1};
  const long tune = allocations_during([&] {
    p.set_mf({VariableKind::Output, 0, 2}, Shape::Gauss, gauss, 2, 0.9, 0.3, 0.3);
    p.set_mf({VariableKind::Input, 3, 1}, Shape::Gauss, gauss, 2, 0.8, 0.1, 0.2);
    y += p.evaluate(x, ws);
  });
  CHECK(tune == 0);
  CHECK(p.mf({VariableKind::Input, 3, 1}).scale == 0.8);
  // A Gaussian input term turned sigmoid and back (same parameter count, another kind of the
  // fuzzification plan: the plan and the rules' slots are rebuilt in place).
  const double sig[2] = {20.0, 0.3};
  const long kind = allocations_during([&] {
    p.set_mf({VariableKind::Input, 0, 0}, Shape::Sig, sig, 2, 0.9, 0.3, 0.1);
    y += p.evaluate(x, ws);
    p.set_mf({VariableKind::Input, 0, 0}, Shape::Gauss, gauss, 2, 0.9, 0.3, 0.3);
    y += p.evaluate(x, ws);
  });
  CHECK(kind == 0);
  FuzzySystem t1 = p.to_type1();
  Workspace w1 = t1.make_workspace();
  CHECK(allocations_during([&] { y += t1.evaluate(x, w1); }) == 0);
  CHECK(y == y);  // keep the work observable
  // The counter does see allocations (so the zeros above mean something).
  CHECK(allocations_during([&] { Workspace w = p.make_workspace(); (void)w; }) > 0);
  const double tri[3] = {-0.5, 0, 0.5};
  CHECK(allocations_during([&] { p.set_mf({VariableKind::Output, 0, 2}, Shape::Tri, tri, 3, 1, 0, 0); }) > 0);
}
