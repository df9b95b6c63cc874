#include "iaofc/sim/sensors.hpp"

#include <algorithm>
#include <cmath>

#include "iaofc/core/counter_stream.hpp"
#include "iaofc/core/pi.hpp"

namespace iaofc::sim {

void apply_sensor_noise(RayReadings& r, const SensorNoise& noise, std::uint64_t seed,
                        std::uint64_t step) {
  if (!noise.enabled()) return;
  const auto key = core::seed_key(seed);
  constexpr double kTwoPi = 2.0 * core::kPi;
  for (int i = 0; i < kNumRays; ++i) {
    // Three draws of the first block of (step, ray): the counter has no free word.
    core::Philox32Stream u(key, {{static_cast<std::uint32_t>(step), static_cast<std::uint32_t>(step >> 32),
                                  static_cast<std::uint32_t>(i), 0x53454e53u /* "SENS" */}}, 0);
    const double u1 = u.uniform(), u2 = u.uniform(), u3 = u.uniform();
    if (u3 < noise.dropout) {
      r.range[i] = 1.0;
      r.obstacle[i] = kNoObstacle;
      continue;
    }
    if (noise.sigma > 0.0) {
      const double g = std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);  // Box-Muller
      r.range[i] = std::clamp(r.range[i] + noise.sigma * g, 0.0, 1.0);
    }
  }
}

}  // namespace iaofc::sim
