#include "iaofc/sim/fuzzy_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace iaofc::sim {
namespace {
const char* const kInputNames[6] = {"DistanceFront", "DistanceFrontLeft", "DistanceFrontRight",
                                    "AngleGoal",     "Turn",              "DistanceGoal"};
}

FuzzyController::FuzzyController(fuzzy::FuzzySystem system, SpeedLaw speed)
    : system_(std::move(system)), speed_(speed) {
  if (system_.num_inputs() < 6)
    throw std::invalid_argument("controller: the fuzzy system needs 6 inputs (DistanceFront, DistanceFrontLeft, "
                                "DistanceFrontRight, AngleGoal, Turn, DistanceGoal), got " +
                                std::to_string(system_.num_inputs()));
  if (system_.num_outputs() < 1) throw std::invalid_argument("controller: the fuzzy system has no output");
  if (!(std::isfinite(speed_.slow_distance) && speed_.slow_distance > 0))
    throw std::invalid_argument("slow_distance: must be > 0");
  if (!(speed_.min_fraction >= 0 && speed_.min_fraction <= 1))
    throw std::invalid_argument("min_fraction: must be in [0, 1]");
  bool by_name = true;
  for (int k = 0; k < 6; ++k) {
    slot_[k] = system_.find_input(kInputNames[k]);
    if (slot_[k] < 0) by_name = false;
  }
  if (!by_name)
    for (int k = 0; k < 6; ++k) slot_[k] = k;
  x_.assign(system_.num_inputs(), 0.0);
  workspace_ = system_.make_workspace();
  law_ = speed_;
}

FuzzyController FuzzyController::type1(const fuzzy::FuzzySystem& system, SpeedLaw speed) {
  return FuzzyController(system.to_type1(), speed);
}

void FuzzyController::reset(const EpisodeContext& ctx) {
  v_max_ = ctx.robot.v_max;
  omega_max_ = ctx.robot.omega_max;
  law_ = speed_;
  if (!std::isnan(ctx.robot.slow_distance)) law_.slow_distance = ctx.robot.slow_distance;
  if (!std::isnan(ctx.robot.min_fraction)) law_.min_fraction = ctx.robot.min_fraction;
}

Command FuzzyController::command(const Observation& obs) {
  x_[slot_[0]] = obs.dfront();
  x_[slot_[1]] = obs.dleft();
  x_[slot_[2]] = obs.dright();
  x_[slot_[3]] = obs.angle_goal;
  x_[slot_[4]] = obs.turn;
  x_[slot_[5]] = obs.distance_goal;
  Command c;
  c.steer = system_.evaluate(x_.data(), workspace_);
  const double d_obs = std::min(obs.dfront(), std::min(obs.dleft(), obs.dright()));
  c.v = v_max_ * std::clamp(d_obs / law_.slow_distance, law_.min_fraction, 1.0);
  c.omega = -c.steer * omega_max_;  // negative Steer = turn left = counter-clockwise
  return c;
}

std::unique_ptr<Controller> FuzzyController::clone() const {
  return std::make_unique<FuzzyController>(*this);
}

std::string FuzzyController::name() const {
  return system_.is_type2() ? "IT2 fuzzy (" + system_.name() + ")" : "type-1 fuzzy (" + system_.name() + ")";
}

}  // namespace iaofc::sim
