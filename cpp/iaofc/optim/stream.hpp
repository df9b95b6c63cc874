// Stream: counter-based random numbers (Philox4x64, Random123).
// A stream is a pure function of (seed, run, iteration, individual, purpose) and a
// draw index, so results never depend on thread scheduling: any thread can make the
// stream of any individual at any iteration and gets the same numbers.
#pragma once
#include <Random123/philox.h>
#include <cmath>
#include <cstdint>

#include "iaofc/core/pi.hpp"

namespace iaofc::optim {

class Stream {
 public:
  // `individual` may be kNoIndividual for draws that belong to the whole iteration.
  static constexpr std::uint64_t kNoIndividual = ~std::uint64_t{0};

  Stream(std::uint64_t seed, std::uint64_t run, std::uint64_t iteration,
         std::uint64_t individual, std::uint64_t purpose)
      : key_{{seed, run}}, ctr_{{iteration, individual, purpose, 0}} {}

  std::uint64_t bits() {
    if (pos_ == 4) refill();
    return out_.v[pos_++];
  }
  // U[0, 1), 53 random bits.
  double uniform() { return static_cast<double>(bits() >> 11) * 0x1.0p-53; }
  // U(0, 1]: safe for log.
  double uniform_open0() { return static_cast<double>((bits() >> 11) + 1) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  // N(0, 1) by Marsaglia's polar method (both values used; no sin/cos, so about
  // twice as fast as Box-Muller; the rejection loop is deterministic per stream).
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
  double cauchy() { return std::tan(core::kPi * (uniform() - 0.5)); }
  // Integer in [0, n) (n > 0); the modulo bias of 64-bit draws is negligible here.
  std::uint64_t below(std::uint64_t n) { return bits() % n; }

 private:
  void refill() {
    out_ = r123::Philox4x64()(ctr_, key_);
    ++ctr_.v[3];
    pos_ = 0;
  }
  r123::Philox4x64::key_type key_;
  r123::Philox4x64::ctr_type ctr_;
  r123::Philox4x64::ctr_type out_{};
  int pos_ = 4;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace iaofc::optim
