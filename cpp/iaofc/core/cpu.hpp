// Whether this CPU runs AVX2, for the kernels compiled twice (baseline and AVX2): the fuzzy
// aggregation, the laser's beams, DWA's nearest points, the random streams' blocks, AO's
// update. Asked once per process. IAOFC_NO_AVX2=1 in the environment (set before the first
// call) takes the baseline kernels on any CPU: their results are the same bit for bit, which
// the tests check that way on AVX2 machines (tests/python/test_cpu_baseline.py).
#pragma once
#include <cstdlib>

// Whether this compiler can build AVX2 kernels beside the baseline ones (target attributes).
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define IAOFC_AVX2_DISPATCH 1
#else
#define IAOFC_AVX2_DISPATCH 0
#endif

namespace iaofc::core {

inline bool cpu_has_avx2() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  // __builtin_cpu_init: this may run before libgcc's own constructor has filled in the CPU model.
  static const bool has = [] {
    const char* off = std::getenv("IAOFC_NO_AVX2");
    if (off && *off && !(off[0] == '0' && off[1] == '\0')) return false;
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return has;
#else
  return false;
#endif
}

}  // namespace iaofc::core
