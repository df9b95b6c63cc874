// TypeReducer: centroid type reduction of an interval type-2 set given as points x
// (non-decreasing) with weight intervals [L_i, U_i]:
//     y_l = min, y_r = max of sum(x theta) / sum(theta), theta_i in [L_i, U_i].
// KM, EKM, IASC, EIASC and Exact give the same interval (to rounding); NieTan is a
// closed-form approximation with y_l = y_r. All allocate nothing.
#pragma once
#include <cstddef>
#include <string>

namespace iaofc::fuzzy {

enum class TypeReduction { KarnikMendel, EKM, IASC, EIASC, Exact, NieTan };

// MATLAB names: "karnikmendel", "ekm", "iasc", "eiasc"; ours: "exact", "nietan".
const char* type_reduction_name(TypeReduction method);
TypeReduction parse_type_reduction(const std::string& name);  // throws std::invalid_argument

struct Interval {
  double lower;
  double upper;
  double mid() const { return 0.5 * (lower + upper); }
};

// Result of reducing one set. `empty` means every U_i is 0 (no rule fired): the
// interval is then undefined and the caller substitutes its fallback.
struct Reduction {
  Interval y{0.0, 0.0};
  bool empty = false;
};

// Totals over all n points (sum x L, sum L, sum x U, sum U), if the caller has them already.
struct Sums {
  double xl = 0.0, l = 0.0, xu = 0.0, u = 0.0;
};

// Reduce n points. Leading and trailing points with U = 0 are ignored; when all L are 0
// the result is [first x with U > 0, last x with U > 0]. Requires L_i <= U_i, all >= 0.
Reduction type_reduce(TypeReduction method, const double* x, const double* L, const double* U,
                      std::size_t n);
Reduction type_reduce(TypeReduction method, const double* x, const double* L, const double* U,
                      std::size_t n, const Sums& sums);

// Running sums are kept so that no denominator is formed by cancellation against a larger
// total (the y_l weights' sum is >= sum L, built from a growing prefix of U and sum L minus a
// prefix of L; y_r mirrored), so tiny lower weights next to large upper ones stay accurate.
//
// The individual algorithms on a trimmed set (U[0] > 0, U[n-1] > 0, not all L zero, n >= 1).
Interval reduce_karnik_mendel(const double* x, const double* L, const double* U, std::size_t n);
Interval reduce_ekm(const double* x, const double* L, const double* U, std::size_t n);
Interval reduce_iasc(const double* x, const double* L, const double* U, std::size_t n);
Interval reduce_eiasc(const double* x, const double* L, const double* U, std::size_t n);
Interval reduce_exact(const double* x, const double* L, const double* U, std::size_t n);
Interval reduce_nie_tan(const double* x, const double* L, const double* U, std::size_t n);

// KM's interval without iterating, from totals per block of `block` points (FuzzySystem's
// fast path): block_sums[4 b ..] = {sum x L, sum L, sum x U, sum U} over block b of
// num_blocks (the last zero padded; n <= num_blocks * block), `totals` over all. The switch
// points are searched at block starts first, then inside one block. Needs totals.l > 0.
Interval reduce_karnik_mendel_blocks(const double* x, const double* L, const double* U, std::size_t n,
                                     const double* block_sums, std::size_t num_blocks, std::size_t block,
                                     const Sums& totals);

}  // namespace iaofc::fuzzy
