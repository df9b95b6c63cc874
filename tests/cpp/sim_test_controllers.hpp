// Controllers shared by the sim tests (test_sim_*.cpp).
#pragma once
#include <memory>
#include <string>

#include "iaofc/sim/controller.hpp"

namespace iaofc::sim::test {

// Drives at a fixed command (a controller with no decisions, for physics tests).
class Constant : public Controller {
 public:
  Constant(double v, double w) : v_(v), w_(w) {}
  void reset(const EpisodeContext&) override {}
  Command command(const Observation&) override { return {v_, w_}; }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<Constant>(*this); }
  std::string name() const override { return "constant"; }

 private:
  double v_, w_;
};

}  // namespace iaofc::sim::test
