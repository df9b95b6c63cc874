// The native controllers by name (the seam for a new native controller): each kind has a name,
// a description, its options (core::OptionSpec) and a factory from validated core::Options, so
// that Python (iaofc.sim.NativeController, CONTROLLERS), the CLI and barn.controller reach a new
// kind with no change to the bindings or the Python package.
//
// Adding a kind: one .cpp with its class (deriving Controller) and its descriptor function
// `ControllerKind <name>_kind()`, and one line in controller_kinds()'s table
// (controller_registry.cpp), which declares that function where it lists it; no header changes.
// DWA, APF and MoveBase predate the registry: they keep their typed, bound Params (docs/sim.md).
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "iaofc/core/options.hpp"
#include "iaofc/sim/controller.hpp"

namespace iaofc::sim {

struct ControllerKind {
  std::string name;         // the registry name: lower case, e.g. "follow_gap"
  std::string description;  // one line: what it is (CONTROLLERS' description)
  std::vector<core::OptionSpec> options;
  // A new controller from options read against `options` (the reader's owner is
  // "controller '<name>'"); may throw std::invalid_argument naming an option.
  std::function<std::unique_ptr<Controller>(const core::OptionReader&)> make;
};

// Every kind, in the table's order.
const std::vector<ControllerKind>& controller_kinds();

// A new controller of kind `name` with `options` (the rest at their defaults). Throws
// std::invalid_argument naming an unknown kind (and listing the kinds) or a bad option
// ("controller 'follow_gap': unknown option ...").
std::unique_ptr<Controller> make_controller(const std::string& name, const core::Options& options = {});

}  // namespace iaofc::sim
