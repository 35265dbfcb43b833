// Internal to hil/model: the pieces both articulated-body implementations
// share (the per-link one in articulated_body.cpp and the four-legs-at-once
// one in articulated_body_legs.cpp): a symmetric 3x3 kept as 6 numbers, the
// 21-number articulated inertia [A B; B^T D], the trunk's 6x6 solve and the
// rigid-body velocity-product force.
#pragma once

#include <cmath>

#include "control/dynamics/robot_model.hpp"

namespace omnileap::hil::aba {

using M3 = double[3][3];

// A symmetric 3x3 as its 6 distinct entries: 00 11 22 01 02 12.
struct Sym3 {
  double d[6];
  static constexpr int index(int i, int l) { return i == l ? i : i + l + 2; }  // 01 -> 3, 02 -> 4, 12 -> 5
  double& at(int i, int l) { return d[index(i, l)]; }
  double at(int i, int l) const { return d[index(i, l)]; }
};

struct Motion {  // [w; v] (motion) or [n; f] (force), as two 3-vectors
  Vec3 w = Vec3::Zero(), v = Vec3::Zero();
};

// Symmetric 6x6 articulated inertia [A B; B^T D]: A and D kept as their 6
// distinct entries each (21 numbers in all, not 36), so the rank-1 downdate,
// the rotation and the shift to the parent never touch a duplicate.
struct ArtInertia {
  Sym3 A, D;
  M3 B;

  void setRigid(const spatial::RigidInertia& I) {
    const Mat3& Ib = I.Ibar;
    A.d[0] = Ib(0, 0), A.d[1] = Ib(1, 1), A.d[2] = Ib(2, 2);
    A.d[3] = Ib(0, 1), A.d[4] = Ib(0, 2), A.d[5] = Ib(1, 2);
    D.d[0] = D.d[1] = D.d[2] = I.m;
    D.d[3] = D.d[4] = D.d[5] = 0.0;
    const Vec3& h = I.h;  // B = skew(h)
    B[0][0] = 0.0, B[0][1] = -h.z(), B[0][2] = h.y();
    B[1][0] = h.z(), B[1][1] = 0.0, B[1][2] = -h.x();
    B[2][0] = -h.y(), B[2][1] = h.x(), B[2][2] = 0.0;
  }
};

// x = A^{-1} b for the symmetric positive definite 6x6 articulated inertia
// of the trunk, by a plain Cholesky factorisation (Eigen's LLT trips
// -Wmaybe-uninitialized inside its AVX-512 reductions). Fully unrolled (the
// loops' bounds are constants once the outer loop is unrolled): as loops it
// was ~1k instructions, 1/7 of the four-leg ABA.
inline Vec6 solveSpd6(const ArtInertia& I, const Vec6& b) {
  double A[6][6];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      A[r][c] = I.A.at(r, c);
      A[r][c + 3] = I.B[r][c];
      A[r + 3][c] = I.B[c][r];
      A[r + 3][c + 3] = I.D.at(r, c);
    }
  double L[6][6], inv[6];
#pragma GCC unroll 6
  for (int j = 0; j < 6; ++j) {
    double d = A[j][j];
#pragma GCC unroll 6
    for (int k = 0; k < j; ++k) d -= L[j][k] * L[j][k];
    inv[j] = 1.0 / std::sqrt(d);
#pragma GCC unroll 6
    for (int i = j + 1; i < 6; ++i) {
      double x = A[i][j];
#pragma GCC unroll 6
      for (int k = 0; k < j; ++k) x -= L[i][k] * L[j][k];
      L[i][j] = x * inv[j];
    }
  }
  double y[6];
#pragma GCC unroll 6
  for (int i = 0; i < 6; ++i) {
    double x = b[i];
#pragma GCC unroll 6
    for (int k = 0; k < i; ++k) x -= L[i][k] * y[k];
    y[i] = x * inv[i];
  }
  Vec6 out;
#pragma GCC unroll 6
  for (int i = 5; i >= 0; --i) {
    double x = y[i];
#pragma GCC unroll 6
    for (int k = i + 1; k < 6; ++k) x -= L[k][i] * out[k];
    out[i] = x * inv[i];
  }
  return out;
}

// v x* (I v) for a rigid inertia: the velocity-product bias force.
inline Motion rigidBias(const spatial::RigidInertia& I, const Motion& v) {
  const Vec3 n = I.Ibar * v.w + I.h.cross(v.v);
  const Vec3 f = I.m * v.v - I.h.cross(v.w);
  return {v.w.cross(n) + v.v.cross(f), v.w.cross(f)};
}

}  // namespace omnileap::hil::aba
