// FuzzyController: a FuzzySystem (interval type-2 or type-1) driving the robot as in the
// paper: inputs DistanceFront, DistanceFrontLeft, DistanceFrontRight, AngleGoal, Turn,
// DistanceGoal; output Steer in [-1, 1]; omega = -Steer * omega_max; speed law
// v = v_max * clamp(min(DF, DLF, DRF) / slow_distance, min_fraction, 1).
#pragma once
#include <array>

#include "iaofc/fuzzy/fuzzy_system.hpp"
#include "iaofc/sim/controller.hpp"

namespace iaofc::sim {

struct SpeedLaw {
  double slow_distance = 0.5;  // normalised reading below which the robot slows down
  double min_fraction = 0.2;   // of v_max
};

class FuzzyController : public Controller {
 public:
  // Inputs are matched by the paper's names when the system has all six, otherwise taken
  // in the order above. Throws std::invalid_argument if the system has fewer than six
  // inputs or no output, or the speed law is invalid.
  explicit FuzzyController(fuzzy::FuzzySystem system, SpeedLaw speed = {});
  // The same rules with every MF made type-1 (lag 0, scale 1).
  static FuzzyController type1(const fuzzy::FuzzySystem& system, SpeedLaw speed = {});

  void reset(const EpisodeContext& ctx) override;
  Command command(const Observation& obs) override;
  std::unique_ptr<Controller> clone() const override;
  std::string name() const override;

  const fuzzy::FuzzySystem& system() const { return system_; }
  // Runs change(system) on this controller's own system, e.g. to set_mf a tuning candidate
  // into it without copying the system. The inputs are matched as at construction, so
  // change must not add or remove variables; a change of shape (terms, rules, num_points)
  // remakes the workspace.
  template <class Change>
  void update_system(Change&& change) {
    change(system_);
    if (!system_.fits(workspace_)) workspace_ = system_.make_workspace();
  }
  const SpeedLaw& speed_law() const { return speed_; }

 private:
  fuzzy::FuzzySystem system_;
  fuzzy::Workspace workspace_;
  SpeedLaw speed_;
  SpeedLaw law_;                   // this episode's: speed_ unless the robot overrides it
  std::array<int, 6> slot_{};      // system input index of DF, DLF, DRF, AG, Turn, DG
  std::vector<double> x_;          // input vector (sized once)
  double v_max_ = 30.0, omega_max_ = 2.0;
};

}  // namespace iaofc::sim
