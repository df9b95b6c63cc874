#include "iaofc/sim/sensors.hpp"

#include <Random123/philox.h>

#include <algorithm>
#include <cmath>

#include "iaofc/core/pi.hpp"

namespace iaofc::sim {

void apply_sensor_noise(RayReadings& r, const SensorNoise& noise, std::uint64_t seed,
                        std::uint64_t step) {
  if (!noise.enabled()) return;
  using G = r123::Philox4x32;
  const G::key_type key = {{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)}};
  constexpr double kInv = 1.0 / 4294967296.0;
  constexpr double kTwoPi = 2.0 * core::kPi;
  for (int i = 0; i < kNumRays; ++i) {
    const G::ctr_type ctr = {{static_cast<std::uint32_t>(step), static_cast<std::uint32_t>(step >> 32),
                              static_cast<std::uint32_t>(i), 0x53454e53u /* "SENS" */}};
    const G::ctr_type u = G()(ctr, key);
    const double u1 = (u[0] + 0.5) * kInv, u2 = (u[1] + 0.5) * kInv, u3 = (u[2] + 0.5) * kInv;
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
