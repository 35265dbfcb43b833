// Articulated-body algorithm (Featherstone, RBDA ch. 7) for the floating
// Mini Cheetah tree, and the semi-implicit Euler integrator.
//
// The trunk is a free 6-DoF root: its articulated inertia IA_0 collects
// every leg, then a_0 = -IA_0^{-1} pA_0 and the third pass pushes the
// accelerations down. Gravity is the trunk's fictitious upward acceleration,
// removed from a_0 at the end. Joint armature adds to D = S^T IA S.
#include "hil/model/articulated_body.hpp"

#include <cmath>

namespace omnileap::hil {

using dyn::kNumLinks;
using spatial::Transform;

namespace {
// x = A^{-1} b for the symmetric positive definite 6x6 articulated inertia
// of the trunk, by a plain Cholesky factorisation (Eigen's LLT trips
// -Wmaybe-uninitialized inside its AVX-512 reductions).
Vec6 solveSpd6(const Mat6& A, const Vec6& b) {
  double L[6][6] = {};
  for (int j = 0; j < 6; ++j) {
    double d = A(j, j);
    for (int k = 0; k < j; ++k) d -= L[j][k] * L[j][k];
    L[j][j] = std::sqrt(d);
    const double inv = 1.0 / L[j][j];
    for (int i = j + 1; i < 6; ++i) {
      double x = A(i, j);
      for (int k = 0; k < j; ++k) x -= L[i][k] * L[j][k];
      L[i][j] = x * inv;
    }
  }
  Vec6 y;
  for (int i = 0; i < 6; ++i) {
    double x = b[i];
    for (int k = 0; k < i; ++k) x -= L[i][k] * y[k];
    y[i] = x / L[i][i];
  }
  for (int i = 5; i >= 0; --i) {
    double x = y[i];
    for (int k = i + 1; k < 6; ++k) x -= L[k][i] * y[k];
    y[i] = x / L[i][i];
  }
  return y;
}
}  // namespace

void forwardDynamics(const dyn::RobotModel& m, const dyn::RobotState& s, const Vec12& tau,
                     const Vec3 foot_force_world[4], dyn::VecV& vdot) {
  Transform X[kNumLinks];
  for (int k = 0; k < kNumLinks; ++k) X[k] = m.jointTransform(k, s.q[k]);
  const Vec6 v0 = spatial::make6(s.omega_body, s.v_body);

  // Pass 1: velocities, velocity-product accelerations c, bias forces pA.
  Vec6 v[kNumLinks], c[kNumLinks], pA[kNumLinks];
  Mat6 IA[kNumLinks];
  for (int k = 0; k < kNumLinks; ++k) {
    const dyn::LinkModel& l = m.link(k);
    const Vec6 vJ = m.motionSubspace(k) * s.qd[k];
    v[k] = X[k].applyMotion(l.parent < 0 ? v0 : v[l.parent]) + vJ;
    c[k] = spatial::crossMotion(v[k], vJ);
    IA[k] = l.inertia_matrix;
    pA[k] = spatial::crossForce(v[k], l.inertia * v[k]);
  }
  if (foot_force_world != nullptr) {
    const Mat3 Rt_body = s.orientation.conjugate().toRotationMatrix();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      // World force into knee-link coordinates: E_knee E_hip E_abad R_body^T f.
      const int k = dyn::kneeLink(leg);
      const Vec3 f = X[k].E * (X[k - 1].E * (X[k - 2].E * (Rt_body * foot_force_world[leg])));
      pA[k] -= spatial::make6(m.footOffset(leg).cross(f), f);
    }
  }
  Mat6 IA0 = m.baseInertiaMatrix();
  Vec6 pA0 = spatial::crossForce(v0, m.baseInertia() * v0);

  // Pass 2: articulated inertias, leaves to root.
  Vec6 U[kNumLinks];
  double Dinv[kNumLinks], u[kNumLinks];
  for (int k = kNumLinks - 1; k >= 0; --k) {
    const dyn::LinkModel& l = m.link(k);
    const int ax = l.axis_index;
    const double sg = l.axis_sign;
    U[k] = sg * IA[k].col(ax);
    Dinv[k] = 1.0 / (sg * U[k][ax] + l.armature);
    u[k] = tau[k] - sg * pA[k][ax];
    const Mat6 Ia = IA[k] - Dinv[k] * U[k] * U[k].transpose();
    const Vec6 pa = pA[k] + Ia * c[k] + (Dinv[k] * u[k]) * U[k];
    if (l.parent < 0) {
      IA0 += spatial::transformInertiaToParentAboutAxis(X[k], ax, Ia);
      pA0 += X[k].transposeApplyForce(pa);
    } else {
      IA[l.parent] += spatial::transformInertiaToParentAboutAxis(X[k], ax, Ia);
      pA[l.parent] += X[k].transposeApplyForce(pa);
    }
  }

  // Pass 3: root acceleration, then joints root to leaves.
  const Vec6 a0 = solveSpd6(IA0, -pA0);
  Vec6 a[kNumLinks];
  for (int k = 0; k < kNumLinks; ++k) {
    const dyn::LinkModel& l = m.link(k);
    a[k] = X[k].applyMotion(l.parent < 0 ? a0 : a[l.parent]) + c[k];
    const double qdd = Dinv[k] * (u[k] - U[k].dot(a[k]));
    a[k][l.axis_index] += l.axis_sign * qdd;
    vdot[6 + k] = qdd;
  }
  vdot.head<6>() = a0 - m.gravityBaseAcceleration(s);
}

void integrate(dyn::RobotState& s, const dyn::VecV& vdot, double dt) {
  s.omega_body += dt * vdot.head<3>();
  s.v_body += dt * vdot.segment<3>(3);
  s.qd += dt * vdot.tail<12>();
  s.q += dt * s.qd;
  s.position += dt * (s.orientation * s.v_body);
  const Vec3 rot = dt * s.omega_body;
  const double angle = rot.norm();
  Quat dq;
  if (angle > 1e-12) {
    dq = Quat(Eigen::AngleAxisd(angle, rot / angle));
  } else {
    dq = Quat(1.0, 0.5 * rot.x(), 0.5 * rot.y(), 0.5 * rot.z());
  }
  s.orientation = (s.orientation * dq).normalized();
}

}  // namespace omnileap::hil
