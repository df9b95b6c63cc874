#include "iaofc/optim/options.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace iaofc::optim {

OptionReader::OptionReader(const std::string& method, const std::vector<OptionSpec>& specs,
                           const Options& given)
    : method_(method), specs_(specs) {
  for (const auto& s : specs_) values_[s.name] = s.default_value;
  for (const auto& [name, value] : given) {
    const OptionSpec* found = nullptr;
    for (const auto& s : specs_)
      if (s.name == name) found = &s;
    if (!found) {
      std::ostringstream msg;
      msg << "method '" << method_ << "': unknown option '" << name << "'";
      if (specs_.empty()) {
        msg << " (it takes no options)";
      } else {
        msg << "; valid options:";
        for (const auto& s : specs_) msg << " " << s.name;
      }
      throw std::invalid_argument(msg.str());
    }
    const bool want_text = std::holds_alternative<std::string>(found->default_value);
    if (want_text != std::holds_alternative<std::string>(value))
      throw std::invalid_argument("method '" + method_ + "': option '" + name + "' must be " +
                                  (want_text ? "a string" : "a number"));
    if (want_text) {
      const auto& v = std::get<std::string>(value);
      bool ok = found->choices.empty();
      for (const auto& c : found->choices) ok = ok || c == v;
      if (!ok) {
        std::string list;
        for (const auto& c : found->choices) list += " '" + c + "'";
        throw std::invalid_argument("method '" + method_ + "': option '" + name + "' = '" + v +
                                    "' is not one of" + list);
      }
    } else {
      const double v = std::get<double>(value);
      if (!std::isfinite(v) || v < found->min || v > found->max) {
        std::ostringstream msg;
        msg << "method '" << method_ << "': option '" << name << "' = " << v
            << " is outside [" << found->min << ", " << found->max << "]";
        throw std::invalid_argument(msg.str());
      }
    }
    values_[name] = value;
  }
}

const OptionSpec& OptionReader::spec(const std::string& name) const {
  for (const auto& s : specs_)
    if (s.name == name) return s;
  throw std::logic_error("option '" + name + "' not declared by " + method_);
}

double OptionReader::number(const std::string& name) const {
  spec(name);
  return std::get<double>(values_.at(name));
}

const std::string& OptionReader::text(const std::string& name) const {
  spec(name);
  return std::get<std::string>(values_.at(name));
}

}  // namespace iaofc::optim
