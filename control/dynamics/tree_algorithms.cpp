// Featherstone's recursive Newton-Euler (inverse dynamics) and composite
// rigid-body (mass matrix) algorithms on the floating-base tree of
// robot_model.hpp. Gravity enters as a fictitious upward acceleration of the
// trunk, so every force below includes it.
#include "control/dynamics/robot_model.hpp"

namespace omnileap::dyn {

namespace {

using spatial::RigidInertia;
using spatial::Transform;

// The same rigid inertia expressed in the parent frame (X: child <- parent).
RigidInertia toParent(const Transform& X, const RigidInertia& I) {
  const Mat3 Et = X.E.transpose();
  RigidInertia o;
  o.m = I.m;
  const Vec3 h = Et * I.h;  // first moment about the child origin, parent axes
  o.h = h + I.m * X.r;
  const Mat3 S = skew(X.r), Hs = skew(h);
  const Mat3 HS = Hs * S;
  // Ibar about the parent origin: E^T Ibar E - Hs S - S Hs - m S S, and
  // S Hs = (Hs S)^T for two skew matrices.
  o.Ibar = Et * I.Ibar * X.E - HS - HS.transpose() - I.m * S * S;
  return o;
}

// S^T f for a joint whose axis is a signed unit vector.
inline double projectAxis(const LinkModel& l, const Vec6& f) { return l.axis_sign * f[l.axis_index]; }

}  // namespace

void RobotModel::inverseDynamics(const RobotState& s, const VecV& vdot, VecV& gen_force) const {
  // Only the joint transforms are needed: world poses stay uncomputed.
  Transform Xp[kNumLinks];
  for (int k = 0; k < kNumLinks; ++k) Xp[k] = jointTransform(k, s.q[k]);
  const Vec6 v0 = spatial::make6(s.omega_body, s.v_body);
  const Vec6 a0 = vdot.head<6>() + gravityBaseAcceleration(s);
  Vec6 v[kNumLinks], a[kNumLinks], f[kNumLinks];
  for (int k = 0; k < kNumLinks; ++k) {
    const LinkModel& l = links_[k];
    const Transform& X = Xp[k];
    const Vec6 S = motionSubspace(k);
    const Vec6 vJ = S * s.qd[k];
    v[k] = X.applyMotion(l.parent < 0 ? v0 : v[l.parent]) + vJ;
    a[k] = X.applyMotion(l.parent < 0 ? a0 : a[l.parent]) + S * vdot[6 + k] + spatial::crossMotion(v[k], vJ);
    f[k] = l.inertia * a[k] + spatial::crossForce(v[k], l.inertia * v[k]);
  }
  Vec6 f0 = base_ * a0 + spatial::crossForce(v0, base_ * v0);
  for (int k = kNumLinks - 1; k >= 0; --k) {
    const LinkModel& l = links_[k];
    gen_force[6 + k] = projectAxis(l, f[k]) + l.armature * vdot[6 + k];
    const Vec6 fp = Xp[k].transposeApplyForce(f[k]);
    if (l.parent < 0)
      f0 += fp;
    else
      f[l.parent] += fp;
  }
  gen_force.head<6>() = f0;
}

void RobotModel::biasForces(const RobotState& s, VecV& c) const { inverseDynamics(s, VecV::Zero(), c); }

void RobotModel::massMatrix(const RobotState& s, MatV& H) const {
  Transform X[kNumLinks];
  for (int k = 0; k < kNumLinks; ++k) X[k] = jointTransform(k, s.q[k]);
  // Composite inertias, leaves to root (parents have lower indices).
  RigidInertia Ic[kNumLinks];
  for (int k = 0; k < kNumLinks; ++k) Ic[k] = links_[k].inertia;
  RigidInertia Ic0 = base_;
  for (int k = kNumLinks - 1; k >= 0; --k) {
    const RigidInertia Ip = toParent(X[k], Ic[k]);
    if (links_[k].parent < 0)
      Ic0 += Ip;
    else
      Ic[links_[k].parent] += Ip;
  }
  H.setZero();
  H.topLeftCorner<6, 6>() = Ic0.matrix();
  for (int k = 0; k < kNumLinks; ++k) {
    Vec6 F = Ic[k] * motionSubspace(k);
    H(6 + k, 6 + k) = projectAxis(links_[k], F) + links_[k].armature;
    int j = k;
    while (links_[j].parent >= 0) {
      F = X[j].transposeApplyForce(F);
      j = links_[j].parent;
      H(6 + j, 6 + k) = H(6 + k, 6 + j) = projectAxis(links_[j], F);
    }
    F = X[j].transposeApplyForce(F);
    H.block<6, 1>(0, 6 + k) = F;
    H.block<1, 6>(6 + k, 0) = F.transpose();
  }
}

}  // namespace omnileap::dyn
