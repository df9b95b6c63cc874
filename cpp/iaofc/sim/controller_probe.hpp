// Drives a controller on given observations, outside an episode: for tests that feed a hand-built
// reading or scan to any controller (native, from the registry, or Python) and check its commands
// against a reference. Not a hot path (it allocates).
#pragma once
#include <vector>

#include "iaofc/sim/controller.hpp"

namespace iaofc::sim {

// One step's observation with the scan given by its ranges (from the sensor, one per beam of the
// context's robot.laser; empty = no scan). The obs.scan pointer is ignored.
struct ObservationCopy {
  Observation obs;
  std::vector<double> scan;
};

// A clone of `controller`, reset with ctx (ctx.scan_beams is set to robot.laser.beams when the
// laser is on, else 0), then commanded once per observation, in order. A scan is completed as
// the laser sensor completes its own: a range below laser.range is a return (obstacle 0), else a
// miss; its origin is the pose moved laser.offset along the heading, its hit points those of the
// laser's beam geometry. Throws std::invalid_argument naming an observation whose scan does not
// have robot.laser.beams ranges (or has one without the laser).
std::vector<Command> probe_controller(const Controller& controller, EpisodeContext ctx,
                                      const std::vector<ObservationCopy>& observations);

}  // namespace iaofc::sim
