// How the simulator writes a number into an error message (shortest ostream form, so
// "0.05", "1e+300", "nan"); one definition for every validator of the layer.
#pragma once
#include <sstream>
#include <string>

namespace iaofc::sim {

inline std::string number_text(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

}  // namespace iaofc::sim
