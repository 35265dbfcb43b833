#include "control/wbc/force_qp.hpp"

#include <cmath>
#include <limits>

namespace omnileap::wbc {

namespace {

// In-place Cholesky A = L L' of a 6x6 SPD matrix (lower triangle of L
// returned, and the reciprocals of its diagonal). A hand-written one:
// Eigen's LLT trips GCC 12's -Wmaybe-uninitialized inside its AVX-512
// reductions under -Werror. Unrolled (the inner bounds are constants once
// the outer loop is), with the divisions by the diagonal as products: as
// plain loops the elimination was ~5k instructions, 1/8 of a WBC call.
bool cholesky6(Mat6& A, double inv_diag[6]) {
#pragma GCC unroll 6
  for (int j = 0; j < 6; ++j) {
    double djj = A(j, j);
#pragma GCC unroll 6
    for (int k = 0; k < j; ++k) djj -= A(j, k) * A(j, k);
    if (!(djj > 0.0)) return false;
    const double ljj = std::sqrt(djj);
    A(j, j) = ljj;
    inv_diag[j] = 1.0 / ljj;
#pragma GCC unroll 6
    for (int i = j + 1; i < 6; ++i) {
      double a = A(i, j);
#pragma GCC unroll 6
      for (int k = 0; k < j; ++k) a -= A(i, k) * A(j, k);
      A(i, j) = a * inv_diag[j];
    }
  }
  return true;
}

// Solves L L' X = X in place, column by column.
template <int C>
void choleskySolve6(const Mat6& L, const double inv_diag[6], Eigen::Matrix<double, 6, C>& X) {
  for (int c = 0; c < C; ++c) {
#pragma GCC unroll 6
    for (int i = 0; i < 6; ++i) {
      double a = X(i, c);
#pragma GCC unroll 6
      for (int k = 0; k < i; ++k) a -= L(i, k) * X(k, c);
      X(i, c) = a * inv_diag[i];
    }
#pragma GCC unroll 6
    for (int i = 5; i >= 0; --i) {
      double a = X(i, c);
#pragma GCC unroll 6
      for (int k = i + 1; k < 6; ++k) a -= L(k, i) * X(k, c);
      X(i, c) = a * inv_diag[i];
    }
  }
}

}  // namespace

Vec12 referenceForces(double mass, double gravity, const bool contact[kNumLegs]) {
  int n = 0;
  for (int i = 0; i < kNumLegs; ++i) n += contact[i] ? 1 : 0;
  Vec12 f = Vec12::Zero();
  if (n == 0) return f;
  const double fz = mass * gravity / double(n);
  for (int i = 0; i < kNumLegs; ++i)
    if (contact[i]) f(3 * i + 2) = fz;
  return f;
}

bool eliminateBaseRelaxation(const dyn::MatV& H, const dyn::VecV& c, const dyn::Mat3V J[kNumLegs],
                             const dyn::VecV& vdot_cmd, Mat6x12& B, Vec6& d) {
  Mat6 L = H.topLeftCorner<6, 6>();
  double inv_diag[6];
  if (!cholesky6(L, inv_diag)) return false;
  for (int i = 0; i < kNumLegs; ++i) B.middleCols<3>(3 * i) = J[i].leftCols<6>().transpose();
  choleskySolve6<kQpVars>(L, inv_diag, B);
  d.noalias() = H.topRows<6>() * vdot_cmd;
  d += c.head<6>();
  choleskySolve6<1>(L, inv_diag, d);
  return true;
}

void buildForceQp(const Mat6x12& B, const Vec6& d, const Vec12& f_ref, const bool contact[kNumLegs],
                  const config::WbcParams& p, ForceQp& qp) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Vec6 w1;
  for (int k = 0; k < 6; ++k) w1(k) = p.w_delta[k];
  const Mat6x12 W1B = w1.asDiagonal() * B;
  // lazyProduct: small fixed sizes; Eigen's blocked GEMM kernel also trips
  // GCC 12's AVX-512 -Wmaybe-uninitialized.
  qp.H.noalias() = B.transpose().lazyProduct(W1B);
  qp.H.diagonal().array() += p.w_force;
  qp.g.noalias() = -(W1B.transpose() * d);
  qp.g -= p.w_force * f_ref;

  qp.A.setZero();
  for (int i = 0; i < kNumLegs; ++i) {
    const int r = 5 * i, x = 3 * i, y = 3 * i + 1, z = 3 * i + 2;
    if (contact[i]) {
      qp.A(r + 0, x) = 1.0; qp.A(r + 0, z) = -p.mu; qp.lb(r + 0) = -inf; qp.ub(r + 0) = 0.0;
      qp.A(r + 1, x) = 1.0; qp.A(r + 1, z) = p.mu;  qp.lb(r + 1) = 0.0;  qp.ub(r + 1) = inf;
      qp.A(r + 2, y) = 1.0; qp.A(r + 2, z) = -p.mu; qp.lb(r + 2) = -inf; qp.ub(r + 2) = 0.0;
      qp.A(r + 3, y) = 1.0; qp.A(r + 3, z) = p.mu;  qp.lb(r + 3) = 0.0;  qp.ub(r + 3) = inf;
      qp.A(r + 4, z) = 1.0; qp.lb(r + 4) = p.f_min; qp.ub(r + 4) = p.f_max;
    } else {
      qp.A(r + 0, x) = 1.0; qp.lb(r + 0) = 0.0; qp.ub(r + 0) = 0.0;
      qp.A(r + 1, y) = 1.0; qp.lb(r + 1) = 0.0; qp.ub(r + 1) = 0.0;
      qp.A(r + 2, z) = 1.0; qp.lb(r + 2) = 0.0; qp.ub(r + 2) = 0.0;
      // Two rows that can never bind keep the row layout fixed.
      qp.A(r + 3, x) = 1.0; qp.lb(r + 3) = -inf; qp.ub(r + 3) = inf;
      qp.A(r + 4, y) = 1.0; qp.lb(r + 4) = -inf; qp.ub(r + 4) = inf;
    }
  }
}

void torqueMap(const dyn::MatV& H, const dyn::VecV& c, const dyn::Mat3V J[kNumLegs], const dyn::VecV& vdot_cmd,
               const Mat6x12& B, const Vec6& d, Mat12& T, Vec12& tau0) {
  const auto H_jb = H.bottomLeftCorner<kNumJoints, 6>();
  T.noalias() = H_jb.lazyProduct(B);
  for (int i = 0; i < kNumLegs; ++i)
    T.block<3, 3>(3 * i, 3 * i) -= J[i].middleCols<3>(6 + 3 * i).transpose();
  tau0.noalias() = H.bottomRows<kNumJoints>() * vdot_cmd;
  tau0 += c.tail<kNumJoints>();
  tau0.noalias() -= H_jb * d;
}

void addTorqueRows(const ForceQp& base, const Mat12& T, const Vec12& tau0, const double tau_max[kJointsPerLeg],
                   double margin, TorqueQp& qp) {
  qp.H = base.H;
  qp.g = base.g;
  qp.A.topRows<kQpRows>() = base.A;
  qp.lb.head<kQpRows>() = base.lb;
  qp.ub.head<kQpRows>() = base.ub;
  qp.A.bottomRows<kNumJoints>() = T;
  for (int j = 0; j < kNumJoints; ++j) {
    const double lim = tau_max[j % kJointsPerLeg] * (1.0 - margin);
    qp.lb(kQpRows + j) = -lim - tau0(j);
    qp.ub(kQpRows + j) = lim - tau0(j);
  }
}

}  // namespace omnileap::wbc
