// A sequential stream of uniform numbers from Philox4x32-10 keyed by (seed, purpose):
// deterministic and independent of threads. Internal to the simulator.
#pragma once
#include <Random123/philox.h>

#include <cstdint>

namespace iaofc::sim {

class PhiloxStream {
 public:
  PhiloxStream(std::uint64_t seed, std::uint32_t purpose) {
    key_[0] = static_cast<std::uint32_t>(seed);
    key_[1] = static_cast<std::uint32_t>(seed >> 32);
    ctr_[0] = 0; ctr_[1] = 0; ctr_[2] = purpose; ctr_[3] = 0;
  }
  // Uniform in (0, 1), 32 bits of resolution.
  double uniform() {
    if (used_ == 4) {
      block_ = r123::Philox4x32()(ctr_, key_);
      ctr_.incr();
      used_ = 0;
    }
    return (static_cast<double>(block_[used_++]) + 0.5) * (1.0 / 4294967296.0);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int integer(int lo, int hi) {  // inclusive
    int k = lo + static_cast<int>(uniform() * (hi - lo + 1));
    return k > hi ? hi : k;
  }

 private:
  r123::Philox4x32::key_type key_{};
  r123::Philox4x32::ctr_type ctr_{};
  r123::Philox4x32::ctr_type block_{};
  int used_ = 4;
};

}  // namespace iaofc::sim
