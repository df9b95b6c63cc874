// Registry: the algorithms by name, their descriptions and option specs, and a
// factory. Unknown method or option -> std::invalid_argument naming it.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "iaofc/optim/algorithm.hpp"
#include "iaofc/optim/options.hpp"

namespace iaofc::optim {

struct MethodInfo {
  std::string name;
  std::string description;  // what it follows, which choices it makes
  std::vector<OptionSpec> options;
};

const std::vector<MethodInfo>& methods();
std::unique_ptr<Algorithm> make_algorithm(const std::string& method, const Vector& lower,
                                          const Vector& upper, const Settings& settings,
                                          const Options& options);

}  // namespace iaofc::optim
