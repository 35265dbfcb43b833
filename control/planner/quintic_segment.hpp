// One quintic segment described by its boundary values: position, velocity
// and acceleration at both ends (the paper's 6x6 boundary matrix M and its
// inverse, written out), and its jerk cost.
#pragma once

namespace omnileap::plan {

// Boundary values of a segment of duration h: b = (p0, v0, a0, p1, v1, a1).
// Writes the coefficients c[0..5] of p(tau) = sum c_k tau^k, tau in [0, h].
// This is M(h)^-1 b, derived by solving the six boundary equations.
inline void quinticFromBoundary(const double b[6], double h, double c[6]) {
  const double ih = 1.0 / h;
  const double ih2 = ih * ih;
  const double ih3 = ih2 * ih;
  const double d = b[3] - b[0];
  c[0] = b[0];
  c[1] = b[1];
  c[2] = 0.5 * b[2];
  c[3] = (10.0 * d - (6.0 * b[1] + 4.0 * b[4]) * h - (1.5 * b[2] - 0.5 * b[5]) * h * h) * ih3;
  c[4] = (-15.0 * d + (8.0 * b[1] + 7.0 * b[4]) * h + (1.5 * b[2] - b[5]) * h * h) * ih3 * ih;
  c[5] = (6.0 * d - 3.0 * (b[1] + b[4]) * h + 0.5 * (b[5] - b[2]) * h * h) * ih3 * ih2;
}

// Integral over [0, h] of p'''(tau)^2 for coefficients c: expanding
// (6 c3 + 24 c4 tau + 60 c5 tau^2)^2 and integrating term by term.
inline double quinticJerkCost(const double c[6], double h) {
  const double h2 = h * h;
  const double h3 = h2 * h;
  return 36.0 * c[3] * c[3] * h + 144.0 * c[3] * c[4] * h2 + (192.0 * c[4] * c[4] + 240.0 * c[3] * c[5]) * h3 +
         720.0 * c[4] * c[5] * h3 * h + 720.0 * c[5] * c[5] * h3 * h2;
}

// Jerk cost of a segment on [0, 1] as a quadratic form in its boundary values,
// J = b^T K b (K = M^-T Q M^-1 on the unit interval). For duration h the
// boundary values scale as b_hat = (p0, h v0, h^2 a0, p1, h v1, h^2 a1) and
// J = b_hat^T K b_hat / h^5, i.e. H_mn = K_mn h^(e_m + e_n - 5) with
// e = kBoundaryOrder.
inline constexpr double kUnitJerkHessian[6][6] = {
    {720.0, 360.0, 60.0, -720.0, 360.0, -60.0},   //
    {360.0, 192.0, 36.0, -360.0, 168.0, -24.0},   //
    {60.0, 36.0, 9.0, -60.0, 24.0, -3.0},         //
    {-720.0, -360.0, -60.0, 720.0, -360.0, 60.0}, //
    {360.0, 168.0, 24.0, -360.0, 192.0, -36.0},   //
    {-60.0, -24.0, -3.0, 60.0, -36.0, 9.0},       //
};
inline constexpr int kBoundaryOrder[6] = {0, 1, 2, 0, 1, 2};

}  // namespace omnileap::plan
