// The virtual-model-control ground-reaction-force QP of a Mini Cheetah sized
// robot (n = 12 forces, m = 20 rows), built from its physical parameters:
//   variables  f = [f1 f2 f3 f4], world-frame force of each foot (FR, FL, RR, RL)
//   cost       (M f - N)' Q (M f - N) + f' W f,  M = [I I I I; [r1]x .. [r4]x],
//              N = [m (a_ref + g); I_B wdot_ref]  (body frame = world frame)
//   QP         H = 2 (M'QM + W), g = -2 M'QN; the constant c = N'QN is left out
//   rows       per foot: fx -+ mu fz on the right side of 0, fy likewise, 5 <= fz <= 250
// Every instance is feasible (fx = fy = 0, fz = 5 on every foot). The sums
// run in one fixed order, element by element, the order of the reference
// files' generator: compiled without fused multiply-adds (qp-gen's objects,
// tools/qp-gen/rules.mk) they give its doubles bit for bit. Elsewhere (the
// unit tests) an FMA may change a last bit, which no test depends on.
#pragma once

#include <limits>

#include "control/qp/dense_qp.hpp"

namespace omnileap::qpgen {

constexpr int kVars = 12, kRows = 20;
constexpr double kMass = 9.0;                                  // kg
constexpr double kGravity[3] = {0.0, 0.0, 9.81};               // added to a_ref
constexpr double kBodyInertia[3] = {0.07, 0.26, 0.242};        // diagonal, kg m^2
constexpr double kQ[6] = {1.0, 1.0, 10.0, 20.0, 10.0, 25.0};   // force, moment weights
constexpr double kWFoot[3] = {5e-5, 50e-5, 2e-5};              // per foot, x y z
constexpr double kMu = 0.5;
constexpr double kFzMin = 5.0, kFzMax = 250.0;                 // N
// Nominal foot positions relative to the CoM [m], FR, FL, RR, RL.
constexpr double kNominalFoot[4][3] = {
    {0.19, -0.11, -0.28}, {0.19, 0.11, -0.28}, {-0.19, -0.11, -0.28}, {-0.19, 0.11, -0.28}};
constexpr double kFootPerturb = 0.03;                          // +- m per coordinate
constexpr double kAxyRange[2] = {-20.0, 20.0}, kAzRange[2] = {10.0, 40.0};  // m/s^2
constexpr double kWdotRange[2] = {-20.0, 20.0};                // rad/s^2

// The raw parameters of one instance (what qp-gen --meta writes).
struct VmcParams {
  double foot[4][3];  // foot minus CoM [m]
  double a_ref[3];    // [m/s^2]
  double wdot_ref[3]; // [rad/s^2]
};

struct VmcQp {
  qp::QpProblem<kVars, kRows> p;
  double c = 0;  // N'QN: J = objective + c is the tracking cost, >= 0
};

inline VmcQp buildVmcQp(const VmcParams& v) {
  double M[6][kVars] = {};
  for (int i = 0; i < 4; ++i) {
    const double x = v.foot[i][0], y = v.foot[i][1], z = v.foot[i][2];
    const double S[3][3] = {{0.0, -z, y}, {z, 0.0, -x}, {-y, x, 0.0}};  // [r]x
    for (int k = 0; k < 3; ++k) {
      M[k][3 * i + k] = 1.0;
      for (int j = 0; j < 3; ++j) M[3 + k][3 * i + j] = S[k][j];
    }
  }
  double N[6];
  for (int k = 0; k < 3; ++k) N[k] = kMass * (v.a_ref[k] + kGravity[k]);
  for (int k = 0; k < 3; ++k) N[3 + k] = kBodyInertia[k] * v.wdot_ref[k];

  VmcQp out;
  auto& p = out.p;
  for (int a = 0; a < kVars; ++a)
    for (int b = 0; b < kVars; ++b) {
      double s = 0.0;
      for (int k = 0; k < 6; ++k) s += M[k][a] * kQ[k] * M[k][b];
      p.H(a, b) = 2.0 * s;
    }
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) p.H(3 * i + k, 3 * i + k) += 2.0 * kWFoot[k];
  for (int a = 0; a < kVars; ++a)  // exactly symmetric: the lower triangle is the upper
    for (int b = a + 1; b < kVars; ++b) p.H(b, a) = p.H(a, b);
  for (int a = 0; a < kVars; ++a) {
    double s = 0.0;
    for (int k = 0; k < 6; ++k) s += M[k][a] * kQ[k] * N[k];
    p.g(a) = -2.0 * s;
  }
  out.c = 0.0;
  for (int k = 0; k < 6; ++k) out.c += kQ[k] * N[k] * N[k];

  constexpr double inf = std::numeric_limits<double>::infinity();
  p.A.setZero();
  for (int i = 0; i < 4; ++i) {
    const int fx = 3 * i, fy = fx + 1, fz = fx + 2, r = 5 * i;
    p.A(r, fx) = 1.0, p.A(r, fz) = -kMu, p.lb(r) = -inf, p.ub(r) = 0.0;  // fx <= mu fz
    p.A(r + 1, fx) = 1.0, p.A(r + 1, fz) = kMu, p.lb(r + 1) = 0.0, p.ub(r + 1) = inf;  // -mu fz <= fx
    p.A(r + 2, fy) = 1.0, p.A(r + 2, fz) = -kMu, p.lb(r + 2) = -inf, p.ub(r + 2) = 0.0;
    p.A(r + 3, fy) = 1.0, p.A(r + 3, fz) = kMu, p.lb(r + 3) = 0.0, p.ub(r + 3) = inf;
    p.A(r + 4, fz) = 1.0, p.lb(r + 4) = kFzMin, p.ub(r + 4) = kFzMax;
  }
  return out;
}

}  // namespace omnileap::qpgen
