// Stream: counter-based random numbers (Philox4x64, Random123; core/counter_stream.hpp).
// A stream is a pure function of (seed, run, iteration, individual, purpose) and a
// draw index, so results never depend on thread scheduling: any thread can make the
// stream of any individual at any iteration and gets the same numbers.
#pragma once
#include <cstdint>

#include "iaofc/core/counter_stream.hpp"

namespace iaofc::optim {

// Key (seed, run); counter (iteration, individual, purpose, draw index).
class Stream : public core::Philox64Stream {
 public:
  // `individual` may be kNoIndividual for draws that belong to the whole iteration.
  static constexpr std::uint64_t kNoIndividual = ~std::uint64_t{0};

  Stream(std::uint64_t seed, std::uint64_t run, std::uint64_t iteration,
         std::uint64_t individual, std::uint64_t purpose)
      : core::Philox64Stream({{seed, run}}, {{iteration, individual, purpose, 0}}, 3) {}
};

}  // namespace iaofc::optim
