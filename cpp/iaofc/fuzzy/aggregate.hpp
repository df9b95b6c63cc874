// Internal: the aggregation of a Mamdani output's clipped curves on the grid. The max-of-min
// kernel (the default operators) has one copy for baseline x86-64 (SSE2) and one for AVX2,
// picked at run time; both give bit-identical results (same operations in the same order),
// exposed only so tests can check that. aggregate_blocks serves every other operator pair.
#pragma once
#include <Eigen/Core>
#include <cstddef>

#include "iaofc/fuzzy/type_reducer.hpp"

namespace iaofc::fuzzy::detail {

// Over a grid of `stride` points (a multiple of 8, zero padded), for the given items (curve
// index, lower and upper firing): AL = max_q min(flo_q, SL_curve), AU likewise, and per block
// of 8 points bs[4 b ..] = {sum y AL, sum AL, sum y AU, sum AU}. Returns the totals: the
// block sums added up in block order.
struct AggregateArgs {
  std::size_t stride, items;
  const int* curve;
  const double *flo, *fup, *SL, *SU, *Y;
  double *AL, *AU, *bs;
};
// False if this build has no SIMD kernels (not x86-64 GCC/Clang); callers then use their own.
constexpr bool aggregate_max_min_available() {
#if defined(__x86_64__) && defined(__GNUC__)
  return true;
#else
  return false;
#endif
}
Sums aggregate_max_min_baseline(const AggregateArgs& a);
Sums aggregate_max_min_avx2(const AggregateArgs& a);  // only call if the CPU has AVX2
// The one FuzzySystem uses: AVX2 when the CPU has it.
Sums aggregate_max_min(const AggregateArgs& a);

// The generic aggregation (any implication and aggregation operator): AL/AU over the padded
// grid, one block of B points at a time with the accumulators in registers: every item (a
// curve clipped at a firing interval) is combined by imp, then agg.
// Also returns the totals the type reducers start from (sum y AL, sum AL, sum y AU, sum AU).
template <int B, class Imp, class Agg>
Sums aggregate_blocks(std::size_t stride, std::size_t items, const int* curve, const double* flo,
                      const double* fup, const double* SL, const double* SU, const double* Y,
                      double* AL, double* AU, double* bs, Imp imp, Agg agg) {
  using Block = Eigen::Array<double, B, 1>;  // fixed size: SIMD packets, no allocation
  using In = Eigen::Map<const Block>;
  using Out = Eigen::Map<Block>;
  Block syl = Block::Zero(), sl = Block::Zero(), syu = Block::Zero(), su = Block::Zero();
  for (std::size_t j0 = 0; j0 < stride; j0 += B) {
    Block l = Block::Zero(), u = Block::Zero();
    for (std::size_t q = 0; q < items; ++q) {
      const std::size_t off = static_cast<std::size_t>(curve[q]) * stride + j0;
      agg(u, imp(fup[q], In(SU + off)));
      agg(l, imp(flo[q], In(SL + off)));
    }
    Out(AU + j0) = u;
    Out(AL + j0) = l;
    const In y(Y + j0);
    const Block yl = y * l, yu = y * u;
    double* b = bs + 4 * (j0 / B);  // per-block totals let KM find its switch point cheaply
    b[0] = yl.sum();
    b[1] = l.sum();
    b[2] = yu.sum();
    b[3] = u.sum();
    syl += yl;
    sl += l;
    syu += yu;
    su += u;
  }
  return Sums{syl.sum(), sl.sum(), syu.sum(), su.sum()};
}

}  // namespace iaofc::fuzzy::detail
