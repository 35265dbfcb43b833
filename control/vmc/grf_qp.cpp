#include "control/vmc/grf_qp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace omnileap::vmc {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

GrfQpWeights grfQpWeights(const config::VmcParams& v) {
  GrfQpWeights w;
  w.Q_force = Vec3(v.Q_diag[0], v.Q_diag[1], v.Q_diag[2]);
  w.Q_moment = Vec3(v.Q_diag[3], v.Q_diag[4], v.Q_diag[5]);
  w.R_torque = Vec3(v.R_diag[0], v.R_diag[1], v.R_diag[2]);
  w.mu = v.mu;
  w.f_min = v.f_min;
  w.f_max = v.f_max;
  return w;
}

void setGrfConstraintMatrix(const GrfQpWeights& w, GrfQpProblem& p) {
  p.A.setZero();
  for (int i = 0; i < 4; ++i) {
    const int r = 5 * i, c = 3 * i;
    p.A(r + 0, c + 0) = 1.0;
    p.A(r + 0, c + 2) = -w.mu;
    p.A(r + 1, c + 0) = 1.0;
    p.A(r + 1, c + 2) = w.mu;
    p.A(r + 2, c + 1) = 1.0;
    p.A(r + 2, c + 2) = -w.mu;
    p.A(r + 3, c + 1) = 1.0;
    p.A(r + 3, c + 2) = w.mu;
    p.A(r + 4, c + 2) = 1.0;
  }
}

void setGrfBounds(const GrfQpWeights& w, const bool contact[4], GrfQpProblem& p) {
  for (int i = 0; i < 4; ++i) {
    const int r = 5 * i;
    p.lb[r + 0] = -kInf;
    p.ub[r + 0] = 0.0;
    p.lb[r + 1] = 0.0;
    p.ub[r + 1] = kInf;
    p.lb[r + 2] = -kInf;
    p.ub[r + 2] = 0.0;
    p.lb[r + 3] = 0.0;
    p.ub[r + 3] = kInf;
    p.lb[r + 4] = contact[i] ? w.f_min : 0.0;
    p.ub[r + 4] = contact[i] ? w.f_max : 0.0;
  }
}

void setGrfCost(const GrfQpWeights& w, const Mat3& R, const Vec3 r_world[4], const Mat3 J_body[4],
                const bool contact[4], const Vec6& N, GrfQpProblem& p) {
  // S_i = [r_i]x; P_i = Qm S_i (rows scaled). Block (i, j) of M'QM is
  // Qf + S_i' Qm S_j = Qf - S_i P_j (S' = -S).
  Mat3 S[4], P[4];
  for (int i = 0; i < 4; ++i) {
    S[i] = skew(r_world[i]);
    P[i] = w.Q_moment.asDiagonal() * S[i];
  }
  const Vec3 qf2 = 2.0 * w.Q_force;
  const Vec3 QfNf = w.Q_force.cwiseProduct(N.head<3>());
  const Vec3 QmNm = w.Q_moment.cwiseProduct(N.tail<3>());
  Mat3 blk, K;
  for (int i = 0; i < 4; ++i) {
    const int ci = 3 * i;
    if (!contact[i]) {
      // Decoupled stand-in (see the header): same optimum, f_i pinned to 0.
      p.H.block<3, 12>(ci, 0).setZero();
      p.H.block<12, 3>(0, ci).setZero();
      p.H.block<3, 3>(ci, ci).diagonal() = qf2;
      p.g.segment<3>(ci).setZero();
      continue;
    }
    // Diagonal block: 2 (Qf + S_i' Qm S_i + K_i W K_i').
    K.noalias() = R * J_body[i];
    blk.noalias() = -S[i] * P[i];
    blk.diagonal() += w.Q_force;
    blk.noalias() += K * w.R_torque.asDiagonal() * K.transpose();
    p.H.block<3, 3>(ci, ci) = 2.0 * blk;
    for (int j = i + 1; j < 4; ++j) {
      if (!contact[j]) continue;
      const int cj = 3 * j;
      blk.noalias() = -S[i] * P[j];
      blk.diagonal() += w.Q_force;
      p.H.block<3, 3>(ci, cj) = 2.0 * blk;
      p.H.block<3, 3>(cj, ci) = 2.0 * blk.transpose();
    }
    // g_i = -2 (Qf Nf + S_i' Qm Nm) = -2 (Qf Nf + (Qm Nm) x r_i).
    p.g.segment<3>(ci) = -2.0 * (QfNf + QmNm.cross(r_world[i]));
  }
  // The off-diagonal blocks are exact transposes of each other. A diagonal
  // block is symmetric in exact arithmetic (S' Qm S and K W K') but its two
  // triangles are rounded differently: make it exactly symmetric.
  for (int i = 0; i < 4; ++i) {
    if (!contact[i]) continue;
    auto D = p.H.block<3, 3>(3 * i, 3 * i);
    const double a = 0.5 * (D(0, 1) + D(1, 0)), b = 0.5 * (D(0, 2) + D(2, 0)),
                 c = 0.5 * (D(1, 2) + D(2, 1));
    D(0, 1) = D(1, 0) = a;
    D(0, 2) = D(2, 0) = b;
    D(1, 2) = D(2, 1) = c;
  }
}

Mat6x12 wrenchMap(const Vec3 r_world[4]) {
  Mat6x12 M;
  for (int i = 0; i < 4; ++i) {
    M.block<3, 3>(0, 3 * i).setIdentity();
    M.block<3, 3>(3, 3 * i) = skew(r_world[i]);
  }
  return M;
}

Vec6 wrenchOf(const Vec3 r_world[4], const Vec12& f) {
  Vec6 w = Vec6::Zero();
  for (int i = 0; i < 4; ++i) {
    const Vec3 fi = f.segment<3>(3 * i);
    w.head<3>() += fi;
    w.tail<3>() += r_world[i].cross(fi);
  }
  return w;
}

double coneViolation(const GrfQpWeights& w, const bool contact[4], const Vec12& f) {
  double v = 0.0;
  for (int i = 0; i < 4; ++i) {
    const double fx = f[3 * i], fy = f[3 * i + 1], fz = f[3 * i + 2];
    const double lo = contact[i] ? w.f_min : 0.0, hi = contact[i] ? w.f_max : 0.0;
    v = std::max(v, fx - w.mu * fz);
    v = std::max(v, -(fx + w.mu * fz));
    v = std::max(v, fy - w.mu * fz);
    v = std::max(v, -(fy + w.mu * fz));
    v = std::max(v, lo - fz);
    v = std::max(v, fz - hi);
  }
  return v;
}

void clipIntoCone(const GrfQpWeights& w, const bool contact[4], Vec12& f) {
  for (int i = 0; i < 4; ++i) {
    if (!contact[i]) {
      f.segment<3>(3 * i).setZero();
      continue;
    }
    const double fz = std::clamp(f[3 * i + 2], w.f_min, w.f_max);
    const double t = w.mu * fz;  // the same product the rows evaluate
    f[3 * i + 0] = std::clamp(f[3 * i + 0], -t, t);
    f[3 * i + 1] = std::clamp(f[3 * i + 1], -t, t);
    f[3 * i + 2] = fz;
  }
}

void fallbackForces(const GrfQpWeights& w, const bool contact[4], const Vec6& N, Vec12& f) {
  int n = 0;
  for (int i = 0; i < 4; ++i) n += contact[i] ? 1 : 0;
  f.setZero();
  if (n > 0) {
    const Vec3 share = N.head<3>() / double(n);
    for (int i = 0; i < 4; ++i)
      if (contact[i]) f.segment<3>(3 * i) = share;
  }
  clipIntoCone(w, contact, f);
}

}  // namespace omnileap::vmc
