// Options of an algorithm: named numbers or strings, validated against the
// algorithm's declared OptionSpecs (unknown name, wrong type, out of range or not
// one of the choices -> std::invalid_argument naming the option).
#pragma once
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace iaofc::optim {

using OptionValue = std::variant<double, std::string>;
using Options = std::map<std::string, OptionValue>;

struct OptionSpec {
  std::string name;
  OptionValue default_value;
  std::string description;
  std::vector<std::string> choices;  // for string options; empty = any number
  double min = -1e300, max = 1e300;  // for numeric options (inclusive)
};

class OptionReader {
 public:
  OptionReader(const std::string& method, const std::vector<OptionSpec>& specs,
               const Options& given);
  double number(const std::string& name) const;
  const std::string& text(const std::string& name) const;

 private:
  const OptionSpec& spec(const std::string& name) const;
  std::string method_;
  std::vector<OptionSpec> specs_;
  Options values_;
};

}  // namespace iaofc::optim
