// Internal: the max-of-min aggregation kernel (the default Mamdani operators), one copy for
// baseline x86-64 (SSE2) and one for AVX2, picked at run time. Both give bit-identical
// results (same operations in the same order); exposed only so tests can check that.
#pragma once
#include <cstddef>

namespace iaofc::fuzzy::detail {

// Over a grid of `stride` points (a multiple of 8, zero padded), for the given items (curve
// index, lower and upper firing): AL = max_q min(flo_q, SL_curve), AU likewise, and per block
// of 8 points bs[4 b ..] = {sum y AL, sum AL, sum y AU, sum AU}.
struct AggregateArgs {
  std::size_t stride, items;
  const int* curve;
  const double *flo, *fup, *SL, *SU, *Y;
  double *AL, *AU, *bs;
};
// False if this build has no SIMD kernels (not x86-64 GCC/Clang); callers then use their own.
bool aggregate_max_min_available();
void aggregate_max_min_baseline(const AggregateArgs& a);
void aggregate_max_min_avx2(const AggregateArgs& a);  // only call if the CPU has AVX2
bool cpu_has_avx2();
// The one FuzzySystem uses: AVX2 when the CPU has it.
void aggregate_max_min(const AggregateArgs& a);

}  // namespace iaofc::fuzzy::detail
