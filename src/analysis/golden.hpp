// The maximum of a unimodal function by golden section, for the profile likelihoods of
// the fits in src/analysis (weibull.cpp, arrest_hazard.cpp).
#pragma once

#include <algorithm>
#include <cmath>

namespace sedonset {

/// Maximum of f on [a, b] by golden section (f unimodal there); best: f there.
template <class F>
double golden_max(F f, double a, double b, int iterations, double* best = nullptr) {
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - r * (b - a), x2 = a + r * (b - a);
  double f1 = f(x1), f2 = f(x2);
  for (int k = 0; k < iterations; ++k) {
    if (f1 < f2) {
      a = x1, x1 = x2, f1 = f2;
      x2 = a + r * (b - a);
      f2 = f(x2);
    } else {
      b = x2, x2 = x1, f2 = f1;
      x1 = b - r * (b - a);
      f1 = f(x1);
    }
  }
  if (best) *best = std::max(f1, f2);
  return f1 > f2 ? x1 : x2;
}

}  // namespace sedonset
