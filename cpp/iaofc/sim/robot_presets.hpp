// The named robots (docs/sim.md, "Robot presets"): one definition each of body, drive, sensor
// and mount, and the episode settings that go with them, read by Python (iaofc.sim.ROBOT_PRESETS),
// the Gymnasium envs and the docs.
#pragma once
#include <string>
#include <vector>

#include "iaofc/sim/episode.hpp"

namespace iaofc::sim {

struct RobotPreset {
  std::string name;
  std::string description;  // one line
  EpisodeOptions options;   // the preset's values; every other option at its default
};

// "paper": the paper's robot (every default). "jackal": BARN's Clearpath Jackal as iaofc's BARN
// protocol has run it so far (a 0.267 m disc, ideal drive, 1081 beams). "jackal_challenge": the
// Jackal as the BARN challenge runs it (the chassis and wheels as boxes, control.yaml's limits
// with reverse, lag and latency, the simulated UST-10, the clock from 0.1 m).
const std::vector<RobotPreset>& robot_presets();
// Throws std::invalid_argument naming robot and the presets.
const RobotPreset& robot_preset(const std::string& name);

}  // namespace iaofc::sim
