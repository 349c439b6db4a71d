// The thrust integrals' reference for the LTG tests: Simpson's rule of the moments
// m_k = int a s^k ds (k = 0..3) over one burning segment [s0, s1] of a constant-flow motor,
// a(s) = vex / (tau - (s - s0)), added to m; independent of the closed forms in gnc/ltg.cpp.
#pragma once

#include <cmath>

namespace rocket6::testing_support {

inline void SimpsonMoments(double s0, double s1, double vex, double tau, double m[4]) {
  const int n = 20000;
  const double h = (s1 - s0) / n;
  for (int i = 0; i <= n; ++i) {
    const double s = s0 + i * h;
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    const double a = vex / (tau - (s - s0));
    for (int k = 0; k < 4; ++k) m[k] += w * h / 3.0 * a * std::pow(s, k);
  }
}

}  // namespace rocket6::testing_support
