#include "iaofc/sim/controller_registry.hpp"

#include <stdexcept>

namespace iaofc::sim {

const std::vector<ControllerKind>& controller_kinds() {
  static const std::vector<ControllerKind> kinds = [] {
    std::vector<ControllerKind> v;
    // One line per kind, in the order CONTROLLERS and docs/sim.md list them: its descriptor,
    // defined in the kind's own .cpp and declared here, so that no header changes.
    { extern ControllerKind follow_gap_kind(); v.push_back(follow_gap_kind()); }
    for (const auto& k : v)
      for (const auto& other : v)
        if (&k != &other && k.name == other.name) throw std::logic_error("controller kind listed twice: " + k.name);
    return v;
  }();
  return kinds;
}

std::unique_ptr<Controller> make_controller(const std::string& name, const core::Options& options) {
  for (const auto& kind : controller_kinds()) {
    if (kind.name != name) continue;
    const core::OptionReader reader("controller '" + name + "'", kind.options, options);
    return kind.make(reader);
  }
  std::string list;
  for (const auto& kind : controller_kinds()) list += (list.empty() ? "" : ", ") + kind.name;
  throw std::invalid_argument("controller '" + name + "': not a native controller kind (kinds: " +
                              (list.empty() ? "none" : list) + ")");
}

}  // namespace iaofc::sim
