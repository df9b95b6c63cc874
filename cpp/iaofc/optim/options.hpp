// Options of an algorithm: core's named options (core/options.hpp), read under the
// algorithm's name ("method 'pso': unknown option ...").
#pragma once
#include <string>
#include <vector>

#include "iaofc/core/options.hpp"

namespace iaofc::optim {

using core::OptionSpec;
using core::Options;
using core::OptionValue;

class OptionReader : public core::OptionReader {
 public:
  OptionReader(const std::string& method, const std::vector<OptionSpec>& specs, const Options& given)
      : core::OptionReader("method '" + method + "'", specs, given) {}
};

}  // namespace iaofc::optim
