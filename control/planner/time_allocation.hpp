// Time allocation of the push (paper Sec. III-A: "accelerates to max
// velocity, keeps its velocity, and decreases"). Reading used here: the
// three quintic segments are the three phases of a per-axis trapezoidal
// velocity profile between v0 and v_end: a linear ramp v0 -> v_c over
// segment 1, v_c held over segment 2, a linear ramp v_c -> v_end over
// segment 3. The cruise velocity v_c is whatever makes the profile cover the
// displacement; the interior knot positions are where the profile puts the
// CoM at T1 and T2. For z (small displacement, large take-off v_z) v_c is
// negative: the body dips before it pushes.
#pragma once

#include <cmath>

namespace omnileap::plan {

// One axis of the trapezoid: start p0, v0; end p_end, v_end; phase durations
// h[0..2] > 0. Returns the cruise velocity; writes the positions at T1, T2.
inline double trapezoidKnots(double p0, double v0, double p_end, double v_end, const double h[3], double* p1,
                             double* p2) {
  const double vc = (p_end - p0 - 0.5 * (v0 * h[0] + v_end * h[2])) / (0.5 * (h[0] + h[2]) + h[1]);
  *p1 = p0 + 0.5 * (v0 + vc) * h[0];
  *p2 = *p1 + vc * h[1];
  return vc;
}

// Ramp-acceleration bound of one trapezoid phase, multiplied by T:
// the smallest T* >= 0 such that every T >= T* satisfies
// |D/c + beta T| <= a f T^2 (a f > 0). That is the largest root of
// a f T^2 - s beta T - s D/c = 0 over both signs s (0 when none is positive);
// shorter feasible windows below T* are ignored on purpose, so that a longer
// push never violates the bound.
inline double rampBoundDuration(double d_over_c, double beta, double af) {
  double t = 0.0;
  for (double s = -1.0; s <= 1.0; s += 2.0) {
    const double disc = beta * beta + 4.0 * af * s * d_over_c;
    if (disc < 0.0) continue;  // parabola never below zero: any T works for this sign
    const double root = (s * beta + std::sqrt(disc)) / (2.0 * af);
    if (root > t) t = root;
  }
  return t;
}

}  // namespace omnileap::plan
