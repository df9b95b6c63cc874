#include "iaofc/fuzzy/defuzz_type1.hpp"

#include <algorithm>
#include <cmath>

namespace iaofc::fuzzy {

// Rounding can put y_l one step above y_r (seen: 8.9e-16) or a Mamdani result a few ulps
// outside a tiny output range; the exact values satisfy lo <= y_l <= y_r <= hi.
Interval settle(Interval iv, double lo, double hi, bool clamp) {
  if (iv.lower > iv.upper) iv.lower = iv.upper = 0.5 * (iv.lower + iv.upper);
  if (clamp) {
    iv.lower = std::min(std::max(iv.lower, lo), hi);
    iv.upper = std::min(std::max(iv.upper, lo), hi);
  }
  return iv;
}

// MATLAB's type-1 defuzzification of the aggregate mu on the grid (fis.c's definitions):
// bisector = first grid point where the running sum reaches half the total; mom = the mean
// of the maximising grid indices; som / lom = the maximising point smallest / largest in
// magnitude (the first one on ties). Needs some mu > 0.
double defuzz_type1(DefuzzMethod m, const double* y, const double* mu, std::size_t n, double lo,
                    double hi) {
  if (m == DefuzzMethod::Bisector) {
    double total = 0.0;
    for (std::size_t j = 0; j < n; ++j) total += mu[j];
    double part = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      part += mu[j];
      if (part >= total / 2) return y[j];
    }
    return y[n - 1];
  }
  double top = 0.0;
  for (std::size_t j = 0; j < n; ++j) top = std::max(top, mu[j]);
  if (m == DefuzzMethod::MOM) {
    double sum = 0.0, count = 0.0;
    for (std::size_t j = 0; j < n; ++j)
      if (mu[j] == top) { sum += static_cast<double>(j); count += 1.0; }
    return lo + (hi - lo) * (sum / count) / static_cast<double>(n - 1);
  }
  std::size_t best = 0;
  bool found = false;
  for (std::size_t j = 0; j < n; ++j) {
    if (mu[j] != top) continue;
    const double d = std::abs(y[j]), b = std::abs(y[best]);
    if (!found || (m == DefuzzMethod::SOM ? d < b : d > b)) best = j;
    found = true;
  }
  return y[best];
}

}  // namespace iaofc::fuzzy
