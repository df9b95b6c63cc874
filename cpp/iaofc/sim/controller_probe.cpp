#include "iaofc/sim/controller_probe.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "iaofc/sim/laser.hpp"

namespace iaofc::sim {

std::vector<Command> probe_controller(const Controller& controller, EpisodeContext ctx,
                                      const std::vector<ObservationCopy>& observations) {
  const LaserConfig& laser = ctx.robot.laser;
  ctx.scan_beams = laser.enabled() ? laser.beams : 0;
  LaserScanner scanner;
  if (laser.enabled()) scanner = LaserScanner(ctx.robot);  // validates the laser's options
  for (std::size_t k = 0; k < observations.size(); ++k) {
    const std::size_t n = observations[k].scan.size();
    if (n != 0 && n != static_cast<std::size_t>(ctx.scan_beams))
      throw std::invalid_argument("observations[" + std::to_string(k) + "].scan: expected " +
                                  std::to_string(ctx.scan_beams) + " ranges (robot.laser.beams), got " +
                                  std::to_string(n));
  }
  const std::unique_ptr<Controller> mine = controller.clone();
  mine->reset(ctx);
  std::vector<Command> out;
  out.reserve(observations.size());
  LaserScan scan;
  for (const ObservationCopy& given : observations) {
    Observation obs = given.obs;
    obs.scan = nullptr;
    if (!given.scan.empty()) {
      const Pose& q = obs.pose;
      const double c = std::cos(q.theta), s = std::sin(q.theta);
      scan.origin = {q.x + laser.offset * c, q.y + laser.offset * s};  // as LaserScanner::scan
      scan.heading = q.theta;
      scan.range = given.scan;
      scan.obstacle.assign(given.scan.size(), kNoObstacle);
      for (std::size_t b = 0; b < given.scan.size(); ++b)
        if (given.scan[b] < laser.range) scan.obstacle[b] = 0;
      scanner.hit_points(scan);
      obs.scan = &scan;
    }
    out.push_back(mine->command(obs));
  }
  return out;
}

}  // namespace iaofc::sim
