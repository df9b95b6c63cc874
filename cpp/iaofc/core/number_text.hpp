// How the library writes a number into an error message: ostream's shortest form at
// `digits` significant digits ("0.05", "1e+300", "nan", "-inf"). Six digits read well; the
// fuzzy engine asks for kRoundTripDigits, so that two parameters that differ print
// differently ("got -0.20000000000000001"). Internal: only the libraries' sources include it.
#pragma once
#include <sstream>
#include <string>

namespace iaofc::core {

constexpr int kRoundTripDigits = 17;  // enough for any double to read back unchanged

inline std::string number_text(double x, int digits = 6) {
  std::ostringstream s;
  s.precision(digits);
  s << x;
  return s.str();
}

}  // namespace iaofc::core
