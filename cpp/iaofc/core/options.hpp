// Named options: numbers or strings, validated against declared OptionSpecs (unknown name,
// wrong type, out of range or not one of the choices -> std::invalid_argument naming the owner
// and the option). The optimizers' registry, the sensors' and the controllers' read them.
#pragma once
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace iaofc::core {

using OptionValue = std::variant<double, std::string>;
using Options = std::map<std::string, OptionValue>;

struct OptionSpec {
  std::string name;
  OptionValue default_value;
  std::string description;
  std::vector<std::string> choices;  // for string options; empty = any string
  double min = -1e300, max = 1e300;  // for numeric options (inclusive)
};

class OptionReader {
 public:
  // owner names the thing in messages, e.g. "method 'pso'" or "sensor 'depth_row'".
  OptionReader(std::string owner, const std::vector<OptionSpec>& specs, const Options& given)
      : owner_(std::move(owner)), specs_(specs) {
    for (const auto& s : specs_) values_[s.name] = s.default_value;
    for (const auto& [name, value] : given) {
      const OptionSpec* found = nullptr;
      for (const auto& s : specs_)
        if (s.name == name) found = &s;
      if (!found) {
        std::ostringstream msg;
        msg << owner_ << ": unknown option '" << name << "'";
        if (specs_.empty()) {
          msg << " (it takes no options)";
        } else {
          msg << "; valid options:";
          for (const auto& s : specs_) msg << " " << s.name;
        }
        throw std::invalid_argument(msg.str());
      }
      check(*found, value);
      values_[name] = value;
    }
  }
  double number(const std::string& name) const {
    spec(name);
    return std::get<double>(values_.at(name));
  }
  const std::string& text(const std::string& name) const {
    spec(name);
    return std::get<std::string>(values_.at(name));
  }
  const Options& values() const { return values_; }

 private:
  void check(const OptionSpec& s, const OptionValue& value) const {
    const bool want_text = std::holds_alternative<std::string>(s.default_value);
    if (want_text != std::holds_alternative<std::string>(value))
      throw std::invalid_argument(owner_ + ": option '" + s.name + "' must be " +
                                  (want_text ? "a string" : "a number"));
    if (want_text) {
      const auto& v = std::get<std::string>(value);
      bool ok = s.choices.empty();
      for (const auto& c : s.choices) ok = ok || c == v;
      if (!ok) {
        std::string list;
        for (const auto& c : s.choices) list += " '" + c + "'";
        throw std::invalid_argument(owner_ + ": option '" + s.name + "' = '" + v + "' is not one of" + list);
      }
    } else {
      const double v = std::get<double>(value);
      if (!std::isfinite(v) || v < s.min || v > s.max) {
        std::ostringstream msg;
        msg << owner_ << ": option '" << s.name << "' = " << v << " is outside [" << s.min << ", " << s.max
            << "]";
        throw std::invalid_argument(msg.str());
      }
    }
  }
  const OptionSpec& spec(const std::string& name) const {
    for (const auto& s : specs_)
      if (s.name == name) return s;
    throw std::logic_error("option '" + name + "' not declared by " + owner_);
  }
  std::string owner_;
  std::vector<OptionSpec> specs_;
  Options values_;
};

}  // namespace iaofc::core
