// CounterStream: random numbers from a counter-based generator (Philox4x32-10 or
// Philox4x64-10, Random123). The stream is a pure function of its key and counter: block i is
// Gen(counter with i added to word draw_word, key), so a draw never depends on threads or on
// the order in which streams are made, and any thread can remake any stream. Callers key
// streams by (seed, purpose, run/individual, iteration, ...), never by thread ids.
// The one header of core/ that needs more than the standard library (Random123, header-only);
// the embeddable fuzzy engine does not use it.
#pragma once
#include <Random123/philox.h>

#include <cmath>
#include <cstdint>
#include <type_traits>

#include "iaofc/core/cpu.hpp"
#include "iaofc/core/pi.hpp"
#if IAOFC_AVX2_DISPATCH
#include <immintrin.h>
#endif

namespace iaofc::core {

#if IAOFC_AVX2_DISPATCH
// hi and lo of the 128-bit products a m, lane by lane: with m = mh 2^32 + ml and a = ah 2^32 + al,
// a m = al ml + (al mh + ah ml) 2^32 + ah mh 2^64, the middle sums taken in two steps so that no
// 64-bit lane overflows.
__attribute__((target("avx2"), always_inline)) inline void philox64_mulhilo_avx2(__m256i a, std::uint64_t m,
                                                                                 __m256i& hi, __m256i& lo) {
  const __m256i lo32 = _mm256_set1_epi64x(0xFFFFFFFFll);
  const __m256i ml = _mm256_set1_epi64x(static_cast<long long>(m & 0xFFFFFFFFu));
  const __m256i mh = _mm256_set1_epi64x(static_cast<long long>(m >> 32));
  const __m256i ah = _mm256_srli_epi64(a, 32);
  const __m256i ll = _mm256_mul_epu32(a, ml), lh = _mm256_mul_epu32(a, mh);
  const __m256i hl = _mm256_mul_epu32(ah, ml), hh = _mm256_mul_epu32(ah, mh);
  const __m256i t = _mm256_add_epi64(lh, _mm256_srli_epi64(ll, 32));
  const __m256i u = _mm256_add_epi64(hl, _mm256_and_si256(t, lo32));
  hi = _mm256_add_epi64(_mm256_add_epi64(hh, _mm256_srli_epi64(t, 32)), _mm256_srli_epi64(u, 32));
  lo = _mm256_or_si256(_mm256_slli_epi64(u, 32), _mm256_and_si256(ll, lo32));
}

// Four consecutive Philox4x64-10 blocks, counters ctr with word draw_word + 0, 1, 2, 3 (wrapping
// like ++ on the word), the same words as r123::Philox4x64 (tested equal): one block per 64-bit
// lane of AVX2 (philox64_mulhilo_avx2: AVX2 has no 64 x 64 -> 128-bit multiply).
// out[4 b + w] = word w of block b. Run only where cpu_has_avx2().
__attribute__((target("avx2"))) inline void philox4x64_x4_avx2(const std::uint64_t ctr[4],
                                                               const std::uint64_t key[2], int draw_word,
                                                               std::uint64_t out[16]) {
  __m256i c[4];
  const __m256i step = _mm256_set_epi64x(3, 2, 1, 0);
  for (int w = 0; w < 4; ++w)  // no register indexed at run time: c stays in registers
    c[w] = _mm256_add_epi64(_mm256_set1_epi64x(static_cast<long long>(ctr[w])),
                            _mm256_and_si256(step, _mm256_set1_epi64x(w == draw_word ? -1 : 0)));
  std::uint64_t k0 = key[0], k1 = key[1];
#if defined(__clang__)
#pragma clang loop unroll(full)
#else
#pragma GCC unroll 10
#endif
  for (int r = 0; r < 10; ++r) {  // unrolled: no copies of the rotated words
    __m256i hi0, lo0, hi1, lo1;
    philox64_mulhilo_avx2(c[0], PHILOX_M4x64_0, hi0, lo0);
    philox64_mulhilo_avx2(c[2], PHILOX_M4x64_1, hi1, lo1);
    const __m256i n0 =
        _mm256_xor_si256(_mm256_xor_si256(hi1, c[1]), _mm256_set1_epi64x(static_cast<long long>(k0)));
    const __m256i n2 =
        _mm256_xor_si256(_mm256_xor_si256(hi0, c[3]), _mm256_set1_epi64x(static_cast<long long>(k1)));
    c[0] = n0;
    c[1] = lo1;
    c[2] = n2;
    c[3] = lo0;
    k0 += PHILOX_W64_0;
    k1 += PHILOX_W64_1;
  }
  // Lanes are blocks, registers words: transpose to block after block.
  const __m256i a01 = _mm256_unpacklo_epi64(c[0], c[1]), b01 = _mm256_unpackhi_epi64(c[0], c[1]);
  const __m256i a23 = _mm256_unpacklo_epi64(c[2], c[3]), b23 = _mm256_unpackhi_epi64(c[2], c[3]);
  auto* o = reinterpret_cast<__m256i*>(out);
  _mm256_storeu_si256(o + 0, _mm256_permute2x128_si256(a01, a23, 0x20));  // block 0
  _mm256_storeu_si256(o + 1, _mm256_permute2x128_si256(b01, b23, 0x20));  // block 1
  _mm256_storeu_si256(o + 2, _mm256_permute2x128_si256(a01, a23, 0x31));  // block 2
  _mm256_storeu_si256(o + 3, _mm256_permute2x128_si256(b01, b23, 0x31));  // block 3
}

// uniform() of four 64-bit words: (w >> 11) 2^-53, the 53-bit integer converted in two exact
// halves (AVX2 converts no 64-bit integers), so the same doubles.
__attribute__((target("avx2"), always_inline)) inline __m256d philox64_uniform_avx2(__m256i w) {
  const __m256i magic = _mm256_set1_epi64x(0x4330000000000000ll);  // 2^52: its low bits hold an integer
  const __m256d magic_d = _mm256_set1_pd(0x1.0p52);
  const __m256i x = _mm256_srli_epi64(w, 11);
  const __m256d hi =
      _mm256_sub_pd(_mm256_castsi256_pd(_mm256_or_si256(_mm256_srli_epi64(x, 26), magic)), magic_d);
  const __m256d lo = _mm256_sub_pd(
      _mm256_castsi256_pd(_mm256_or_si256(_mm256_and_si256(x, _mm256_set1_epi64x((1ll << 26) - 1)), magic)),
      magic_d);
  return _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(hi, _mm256_set1_pd(0x1.0p26)), lo),
                       _mm256_set1_pd(0x1.0p-53));
}

// The polar method's tries (CounterStream::normal) on the pairs of 64-bit words w[0..words), four
// pairs at a time: u = 2 uniform - 1 and v likewise, s = u u + v v (the same operations); the
// accepted pairs (0 < s < 1) appended to U, V, S in order (whole groups of four stored: U, V, S need
// 3 entries beyond want) and counted in got, up to want; returns the words used, up to the pair that
// made got reach want.
__attribute__((target("avx2"))) inline int polar_tries_avx2(const std::uint64_t* w, int words, double* U,
                                                            double* V, double* S, int& got, int want) {
  // Lane permutations that move the accepted lanes of a 4-bit mask to the front (as 32-bit halves).
  alignas(32) static constexpr std::int32_t kPack[16][8] = {
      {0, 1, 0, 1, 0, 1, 0, 1}, {0, 1, 0, 1, 0, 1, 0, 1}, {2, 3, 0, 1, 0, 1, 0, 1}, {0, 1, 2, 3, 0, 1, 0, 1},
      {4, 5, 0, 1, 0, 1, 0, 1}, {0, 1, 4, 5, 0, 1, 0, 1}, {2, 3, 4, 5, 0, 1, 0, 1}, {0, 1, 2, 3, 4, 5, 0, 1},
      {6, 7, 0, 1, 0, 1, 0, 1}, {0, 1, 6, 7, 0, 1, 0, 1}, {2, 3, 6, 7, 0, 1, 0, 1}, {0, 1, 2, 3, 6, 7, 0, 1},
      {4, 5, 6, 7, 0, 1, 0, 1}, {0, 1, 4, 5, 6, 7, 0, 1}, {2, 3, 4, 5, 6, 7, 0, 1}, {0, 1, 2, 3, 4, 5, 6, 7}};
  const __m256d one = _mm256_set1_pd(1.0), two = _mm256_set1_pd(2.0), zero = _mm256_setzero_pd();
  int p = 0;
  for (; p + 8 <= words && got < want; p += 8) {
    const __m256i a = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(w + p));
    const __m256i b = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(w + p + 4));
    // (w0 w4 w2 w6), (w1 w5 w3 w7) -> pairs in order
    const __m256i wu = _mm256_permute4x64_epi64(_mm256_unpacklo_epi64(a, b), 0xD8);
    const __m256i wv = _mm256_permute4x64_epi64(_mm256_unpackhi_epi64(a, b), 0xD8);
    const __m256d u = _mm256_sub_pd(_mm256_mul_pd(two, philox64_uniform_avx2(wu)), one);
    const __m256d v = _mm256_sub_pd(_mm256_mul_pd(two, philox64_uniform_avx2(wv)), one);
    const __m256d s = _mm256_add_pd(_mm256_mul_pd(u, u), _mm256_mul_pd(v, v));
    const int m = _mm256_movemask_pd(
        _mm256_and_pd(_mm256_cmp_pd(s, one, _CMP_LT_OQ), _mm256_cmp_pd(s, zero, _CMP_NEQ_OQ)));
    const __m256i pack = _mm256_load_si256(reinterpret_cast<const __m256i*>(kPack[m]));
    _mm256_storeu_pd(U + got, _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(u), pack)));
    _mm256_storeu_pd(V + got, _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(v), pack)));
    _mm256_storeu_pd(S + got, _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(s), pack)));
    const int c = __builtin_popcount(static_cast<unsigned>(m));
    if (got + c >= want) {  // the last group: stop after the pair that completes want
      unsigned rest = static_cast<unsigned>(m);
      for (int q = got + 1; q < want; ++q) rest &= rest - 1;  // drop the lowest set bits before it
      got = want;
      return p + 2 * (__builtin_ctz(rest) + 1);
    }
    got += c;
  }
  return p;
}

// The polar method's normals of accepted pairs i < pairs, four at a time (the operations of
// CounterStream::normal): m = sqrt(-2 L / S), out[2 i] = U m, out[2 i + 1] = V m. Returns the pairs
// done (a multiple of 4).
__attribute__((target("avx2"))) inline int polar_scale_avx2(const double* U, const double* V, const double* L,
                                                            const double* S, int pairs, double* out) {
  const __m256d minus2 = _mm256_set1_pd(-2.0);
  int i = 0;
  for (; i + 4 <= pairs; i += 4) {
    const __m256d m =
        _mm256_sqrt_pd(_mm256_div_pd(_mm256_mul_pd(minus2, _mm256_loadu_pd(L + i)), _mm256_loadu_pd(S + i)));
    const __m256d a = _mm256_mul_pd(_mm256_loadu_pd(U + i), m), b = _mm256_mul_pd(_mm256_loadu_pd(V + i), m);
    const __m256d lo = _mm256_unpacklo_pd(a, b),
                  hi = _mm256_unpackhi_pd(a, b);  // (a0 b0 a2 b2), (a1 b1 a3 b3)
    _mm256_storeu_pd(out + 2 * i, _mm256_permute2f128_pd(lo, hi, 0x20));
    _mm256_storeu_pd(out + 2 * i + 4, _mm256_permute2f128_pd(lo, hi, 0x31));
  }
  return i;
}
#endif

template <class Gen>
class CounterStream {
 public:
  using key_type = typename Gen::key_type;
  using ctr_type = typename Gen::ctr_type;
  using word = typename ctr_type::value_type;
  static constexpr int kWordBits = 8 * static_cast<int>(sizeof(word));

  // draw_word: the counter word that numbers the blocks (one the keying leaves at 0; a stream
  // that uses its first block only may name any).
  CounterStream(key_type key, ctr_type counter, int draw_word)
      : key_(key), ctr_(counter), draw_word_(draw_word) {}

  word bits() {
    if (pos_ == len_) refill();
    return out_[pos_++];
  }
  // Let each refill compute `blocks` (1..kMaxBlocks) consecutive blocks at once: the same words
  // in the same order, but independent blocks overlap in the pipeline instead of each waiting
  // for its ten dependent rounds. For a stream about to draw many words (a Levy step).
  void set_blocks_per_refill(int blocks) { blocks_ = blocks < 1 ? 1 : (blocks > kMaxBlocks ? kMaxBlocks : blocks); }
  // 32-bit words: (w + 1/2) 2^-32, in (0, 1). 64-bit words: the top 53 bits, in [0, 1).
  double uniform() { return word_uniform(bits()); }
  static double word_uniform(word w) {
    if constexpr (kWordBits == 64) {
      return static_cast<double>(w >> 11) * 0x1.0p-53;
    } else {
      return (static_cast<double>(w) + 0.5) * (1.0 / 4294967296.0);
    }
  }
  // In (0, 1]: safe for log.
  double uniform_open0() {
    if constexpr (kWordBits == 64) {
      return static_cast<double>((bits() >> 11) + 1) * 0x1.0p-53;
    } else {
      return uniform();
    }
  }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  // Integer in [lo, hi] (inclusive), from one uniform draw.
  int integer(int lo, int hi) {
    const int k = lo + static_cast<int>(uniform() * (hi - lo + 1));
    return k > hi ? hi : k;
  }
  // Integer in [0, n) (n > 0); the modulo bias of 64-bit draws is negligible here.
  std::uint64_t below(std::uint64_t n) { return bits() % n; }
  // N(0, 1) by Marsaglia's polar method (both values used; no sin/cos, so about twice as
  // fast as Box-Muller; the rejection loop is deterministic per stream).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double m = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * m;
    has_spare_ = true;
    return u * m;
  }
  // out[k] = normal() for k < n: the same values, and the stream left as n calls leave it. The
  // polar method's tries run on the words already drawn, in a loop without calls, and the logs
  // and square roots of the accepted pairs after it (so that those overlap).
  void normals(double* out, int n) {
    int k = 0;
    if (n > 0 && has_spare_) {
      out[k++] = spare_;
      has_spare_ = false;
    }
    constexpr int kPairs = 32;  // per pass (+ 3: polar_tries_avx2 stores whole groups of four)
    double U[kPairs + 3], V[kPairs + 3], S[kPairs + 3];
#if IAOFC_AVX2_DISPATCH
    const bool avx2 = kWordBits == 64 && cpu_has_avx2();
#endif
    while (k < n) {
      const int want = (n - k + 1) / 2 < kPairs ? (n - k + 1) / 2 : kPairs;
      int got = 0;
#if IAOFC_AVX2_DISPATCH
      if constexpr (kWordBits == 64) {
        if (avx2) {
          collect_pairs_avx2(U, V, S, got, want);
        } else {
          collect_pairs(U, V, S, got, want);
        }
      } else {
        collect_pairs(U, V, S, got, want);
      }
#else
      collect_pairs(U, V, S, got, want);
#endif
      double L[kPairs];
      logs(S, L, got);
      const int full = got < (n - k) / 2 ? got : (n - k) / 2;  // pairs that fit whole; then maybe a half
      int i = 0;
#if IAOFC_AVX2_DISPATCH
      if (avx2) i = polar_scale_avx2(U, V, L, S, full, out + k);
#endif
      for (; i < got; ++i) {
        const double m = std::sqrt(-2.0 * L[i] / S[i]);
        out[k + 2 * i] = U[i] * m;
        if (i < full) {
          out[k + 2 * i + 1] = V[i] * m;
        } else {
          spare_ = V[i] * m;
          has_spare_ = true;
        }
      }
      k += full + got;  // 2 full + (got - full)
    }
  }
  // Standard Cauchy by inversion.
  double cauchy() { return std::tan(kPi * (uniform() - 0.5)); }

 private:
  static constexpr int kMaxBlocks = 4;
  // normals(): the accepted pairs of the polar method's tries appended to U, V, S until got is want.
  void collect_pairs(double* U, double* V, double* S, int& got, int want) {
    while (got < want) {
      if (len_ - pos_ < 2) refill_keeping(len_ - pos_);
      int p = pos_;
      for (; p + 2 <= len_ && got < want; p += 2) {  // stored always, kept if accepted
        const double u = 2.0 * word_uniform(out_[p]) - 1.0, v = 2.0 * word_uniform(out_[p + 1]) - 1.0;
        const double s = u * u + v * v;
        U[got] = u;
        V[got] = v;
        S[got] = s;
        got += !(s >= 1.0 || s == 0.0);
      }
      pos_ = p;
    }
  }
#if IAOFC_AVX2_DISPATCH
  // The same, four tries at a time where a refill holds whole groups (64-bit words, four blocks).
  __attribute__((target("avx2"))) void collect_pairs_avx2(double* U, double* V, double* S, int& got,
                                                          int want) {
    while (got < want) {
      if (len_ - pos_ < 2) refill_keeping(len_ - pos_);
      int p = pos_ + polar_tries_avx2(out_ + pos_, len_ - pos_, U, V, S, got, want);
      for (; p + 2 <= len_ && got < want; p += 2) {
        const double u = 2.0 * word_uniform(out_[p]) - 1.0, v = 2.0 * word_uniform(out_[p + 1]) - 1.0;
        const double s = u * u + v * v;
        U[got] = u;
        V[got] = v;
        S[got] = s;
        got += !(s >= 1.0 || s == 0.0);
      }
      pos_ = p;
    }
  }
#endif
  // L[i] = std::log(S[i]): a loop of its own, so that the caller's constants are not reloaded
  // around every call.
  [[gnu::noinline]] static void logs(const double* S, double* L, int n) {
    for (int i = 0; i < n; ++i) L[i] = std::log(S[i]);
  }
  void refill() { refill_keeping(0); }
  // The next blocks after the last `keep` unread words (kept in front of them, so that a pair of
  // words never spans two refills in normals()).
  void refill_keeping(int keep) {
    for (int i = 0; i < keep; ++i) out_[i] = out_[len_ - keep + i];
    word* dst = out_ + keep;
    pos_ = 0;
    len_ = keep + 4 * blocks_;
#if IAOFC_AVX2_DISPATCH
    if constexpr (std::is_same_v<Gen, r123::Philox4x64>) {
      if (blocks_ == 4 && cpu_has_avx2()) {
        philox4x64_x4_avx2(ctr_.v, key_.v, draw_word_, dst);
        ctr_[draw_word_] += 4;
        return;
      }
    }
#endif
    for (int b = 0; b < blocks_; ++b) {
      const ctr_type o = Gen()(ctr_, key_);
      for (int w = 0; w < 4; ++w) dst[4 * b + w] = o[w];
      ++ctr_[draw_word_];
    }
  }
  key_type key_;
  ctr_type ctr_;
  word out_[4 * kMaxBlocks + 1] = {};  // + the word refill_keeping may keep
  int draw_word_;
  int pos_ = 0, len_ = 0, blocks_ = 1;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

using Philox32Stream = CounterStream<r123::Philox4x32>;
using Philox64Stream = CounterStream<r123::Philox4x64>;

// One Philox4x32-10 block, the same function as r123::Philox4x32()({{c0, c1, c2, c3}}, {{k0,
// k1}}) (tested equal), written with plain 32 x 32 -> 64-bit products so that a loop over
// counters vectorises (the laser draws a block per two beams every step).
inline void philox4x32_block(std::uint32_t c0, std::uint32_t c1, std::uint32_t c2, std::uint32_t c3, std::uint32_t k0,
                             std::uint32_t k1, std::uint32_t out[4]) {
  for (int r = 0; r < 10; ++r) {
    const std::uint64_t p0 = static_cast<std::uint64_t>(0xD2511F53u) * c0;
    const std::uint64_t p1 = static_cast<std::uint64_t>(0xCD9E8D57u) * c2;
    const std::uint32_t n0 = static_cast<std::uint32_t>(p1 >> 32) ^ c1 ^ k0;
    const std::uint32_t n2 = static_cast<std::uint32_t>(p0 >> 32) ^ c3 ^ k1;
    c1 = static_cast<std::uint32_t>(p1);
    c3 = static_cast<std::uint32_t>(p0);
    c0 = n0;
    c2 = n2;
    k0 += 0x9E3779B9u;
    k1 += 0xBB67AE85u;
  }
  out[0] = c0;
  out[1] = c1;
  out[2] = c2;
  out[3] = c3;
}

// The key of a 32-bit-word stream for a 64-bit seed: (low word, high word).
inline r123::Philox4x32::key_type seed_key(std::uint64_t seed) {
  return {{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)}};
}

}  // namespace iaofc::core
