// Type-1 defuzzification of an aggregated curve on the output grid, and the settling of a
// type-reduced interval (library-internal: used by FuzzySystem's inference).
#pragma once
#include <cstddef>

#include "iaofc/fuzzy/fuzzy_system.hpp"

namespace iaofc::fuzzy {

Interval settle(Interval iv, double lo, double hi, bool clamp);
double defuzz_type1(DefuzzMethod m, const double* y, const double* mu, std::size_t n, double lo,
                    double hi);

}  // namespace iaofc::fuzzy
