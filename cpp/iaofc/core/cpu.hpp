// Whether this CPU runs AVX2, for the kernels compiled twice (baseline and AVX2): the fuzzy
// aggregation, the laser's beams, DWA's nearest points. Asked once per process.
#pragma once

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
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return has;
#else
  return false;
#endif
}

}  // namespace iaofc::core
