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

#include "iaofc/core/pi.hpp"

namespace iaofc::core {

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
  double uniform() {
    if constexpr (kWordBits == 64) {
      return static_cast<double>(bits() >> 11) * 0x1.0p-53;
    } else {
      return (static_cast<double>(bits()) + 0.5) * (1.0 / 4294967296.0);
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
  // Standard Cauchy by inversion.
  double cauchy() { return std::tan(kPi * (uniform() - 0.5)); }

 private:
  static constexpr int kMaxBlocks = 4;
  void refill() {
    for (int b = 0; b < blocks_; ++b) {
      const ctr_type o = Gen()(ctr_, key_);
      for (int w = 0; w < 4; ++w) out_[4 * b + w] = o[w];
      ++ctr_[draw_word_];
    }
    len_ = 4 * blocks_;
    pos_ = 0;
  }
  key_type key_;
  ctr_type ctr_;
  word out_[4 * kMaxBlocks] = {};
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
