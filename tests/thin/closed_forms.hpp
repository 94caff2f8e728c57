#pragma once
// Closed forms the thin tests check the library against, written out independently of it.
#include <cmath>

namespace thin_test {

/// A rest-to-rest trapezoidal move: cruise when d ≥ v²/a (t = d/v + v/a), else 2√(d/a).
inline double trapezoid(double d, double v, double a) {
  d = std::abs(d);
  if (d == 0.0) return 0.0;
  return d >= v * v / a ? d / v + v / a : 2.0 * std::sqrt(d / a);
}

}  // namespace thin_test
