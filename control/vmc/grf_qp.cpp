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
  // Block (i, j) of M'QM is Qf + S_i' Qm S_j, S_i = [r_i]x. Written out
  // entry by entry (S has six nonzeros; the 3x3 products through Eigen were
  // most of this function's cost): with columns s0 = (0, z, -y),
  // s1 = (-z, 0, x), s2 = (y, -x, 0) of S, entry (a, b) is s_a(r_i)' Qm s_b(r_j).
  // Every block of H is written (no stale entries when the contact pattern
  // changes); block (j, i) is the exact transpose of block (i, j), and a
  // diagonal block's upper triangle is copied from its lower one, so H is
  // exactly symmetric.
  const double qx = w.Q_moment.x(), qy = w.Q_moment.y(), qz = w.Q_moment.z();
  const double fx = w.Q_force.x(), fy = w.Q_force.y(), fz = w.Q_force.z();
  double* H = p.H.data();  // column-major 12 x 12
  auto put = [H](int row, int col, double v) { H[row + 12 * col] = v; };
  for (int i = 0; i < 4; ++i) {
    const int ci = 3 * i;
    const double xi = r_world[i].x(), yi = r_world[i].y(), zi = r_world[i].z();
    for (int j = i; j < 4; ++j) {
      const int cj = 3 * j;
      double B[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
      if (contact[i] && contact[j]) {
        const double xj = r_world[j].x(), yj = r_world[j].y(), zj = r_world[j].z();
        B[0][0] = fx + qy * (zi * zj) + qz * (yi * yj);
        B[1][1] = fy + qx * (zi * zj) + qz * (xi * xj);
        B[2][2] = fz + qx * (yi * yj) + qy * (xi * xj);
        B[0][1] = -qz * (yi * xj);
        B[1][0] = -qz * (xi * yj);
        B[0][2] = -qy * (zi * xj);
        B[2][0] = -qy * (xi * zj);
        B[1][2] = -qx * (zi * yj);
        B[2][1] = -qx * (yi * zj);
        if (i == j) {
          // + K W K', K = R J_i (torque weights in joint space).
          const Mat3 K = R * J_body[i];
          const Vec3& wr = w.R_torque;
          for (int a = 0; a < 3; ++a)
            for (int c = 0; c <= a; ++c)
              B[a][c] += K(a, 0) * wr.x() * K(c, 0) + K(a, 1) * wr.y() * K(c, 1) + K(a, 2) * wr.z() * K(c, 2);
          B[0][1] = B[1][0];
          B[0][2] = B[2][0];
          B[1][2] = B[2][1];
        }
      } else if (i == j) {
        // Decoupled stand-in for a swing foot (see the header).
        B[0][0] = fx;
        B[1][1] = fy;
        B[2][2] = fz;
      }
      for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 3; ++c) {
          const double v = 2.0 * B[a][c];
          put(ci + a, cj + c, v);
          if (j != i) put(cj + c, ci + a, v);
        }
    }
  }
  // g_i = -2 (Qf Nf + S_i' Qm Nm) = -2 (Qf Nf + (Qm Nm) x r_i); 0 for a swing foot.
  const Vec3 QfNf = w.Q_force.cwiseProduct(N.head<3>());
  const Vec3 QmNm = w.Q_moment.cwiseProduct(N.tail<3>());
  for (int i = 0; i < 4; ++i) {
    if (contact[i])
      p.g.segment<3>(3 * i) = -2.0 * (QfNf + QmNm.cross(r_world[i]));
    else
      p.g.segment<3>(3 * i).setZero();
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
