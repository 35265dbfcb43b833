// Featherstone's recursive Newton-Euler (inverse dynamics) and composite
// rigid-body (mass matrix) algorithms on the floating-base tree of
// robot_model.hpp. Gravity enters as a fictitious upward acceleration of the
// trunk, so every force below includes it.
//
// Specialised for this tree (the whole-body controller runs both every
// tick): every joint is revolute about a coordinate axis of its link frame,
// so a joint transform is one cos/sin pair mixing the two other
// coordinates (AxisRotation), spatial vectors are kept as two 3-vectors,
// and the composite inertia's shift to the parent is the closed form of
// the parallel-axis terms. Results equal the generic Transform/Mat3 code to
// rounding (tests/unit/dynamics/tree_reference_test.cpp, 1e-12).
#include "control/dynamics/robot_model.hpp"

#include <cmath>

#include "control/dynamics/joint_sincos.hpp"
#include "control/dynamics/tree_algorithms_legs.hpp"

namespace omnileap::dyn {

namespace {

using spatial::RigidInertia;

// E = Rot(a, th)^T, th = -axis_sign q (see jointTransform): parent -> child
// coordinates only mix the two coordinates j, k other than the axis a.
struct AxisRotation {
  int a = 0, j = 1, k = 2;
  double c = 1.0, s = 0.0;  // cos th, sin th

  void set(const LinkModel& l, double cos_q, double sin_q) {
    a = l.axis_index, j = (a + 1) % 3, k = (a + 2) % 3;
    c = cos_q, s = -l.axis_sign * sin_q;
  }
  Vec3 toChild(const Vec3& x) const {  // E x
    Vec3 y;
    y[a] = x[a];
    y[j] = c * x[j] - s * x[k];
    y[k] = s * x[j] + c * x[k];
    return y;
  }
  Vec3 toParent(const Vec3& x) const {  // E^T x
    Vec3 y;
    y[a] = x[a];
    y[j] = c * x[j] + s * x[k];
    y[k] = -s * x[j] + c * x[k];
    return y;
  }
  // E^T M E for a symmetric M, both triangles written from one.
  Mat3 congruenceSymmetric(const Mat3& M) const {
    const double cc = c * c, ss = s * s, cs = c * s;
    const double mjj = M(j, j), mkk = M(k, k), mjk = M(j, k), maj = M(a, j), mak = M(a, k);
    Mat3 O;
    O(a, a) = M(a, a);
    O(a, j) = O(j, a) = c * maj + s * mak;
    O(a, k) = O(k, a) = -s * maj + c * mak;
    O(j, j) = cc * mjj + 2.0 * cs * mjk + ss * mkk;
    O(k, k) = ss * mjj - 2.0 * cs * mjk + cc * mkk;
    O(j, k) = O(k, j) = cs * (mkk - mjj) + (cc - ss) * mjk;
    return O;
  }
};

struct Spatial {  // [w; v] (motion) or [n; f] (force)
  Vec3 w = Vec3::Zero(), v = Vec3::Zero();
};

// Motion parent -> child: [E w; E (v - r x w)].
inline Spatial motionToChild(const AxisRotation& E, const Vec3& r, const Spatial& m) {
  return {E.toChild(m.w), E.toChild(m.v - r.cross(m.w))};
}
// Force child -> parent (X^T f): [E^T n + r x (E^T f); E^T f].
inline Spatial forceToParent(const AxisRotation& E, const Vec3& r, const Spatial& f) {
  const Vec3 ff = E.toParent(f.v);
  return {E.toParent(f.w) + r.cross(ff), ff};
}
// x x (wj e_a): zero on the axis.
inline Vec3 crossAxis(const AxisRotation& E, const Vec3& x, double wj) {
  Vec3 y;
  y[E.a] = 0.0;
  y[E.j] = wj * x[E.k];
  y[E.k] = -wj * x[E.j];
  return y;
}

// The rigid inertia I (child frame) in the parent frame. With h' = E^T h
// and S = skew(r): h_p = h' + m r and
//   Ibar_p = E^T Ibar E - (skew(h') S + S skew(h')) - m S S
//          = E^T Ibar E - (r h'^T + h' r^T) + 2 (h'.r) 1 - m (r r^T - |r|^2 1),
// from skew(x) skew(y) = y x^T - (x.y) 1.
RigidInertia toParent(const AxisRotation& E, const Vec3& r, const RigidInertia& I) {
  RigidInertia o;
  o.m = I.m;
  const Vec3 h = E.toParent(I.h);
  o.h = h + I.m * r;
  const Mat3 A = E.congruenceSymmetric(I.Ibar);
  const double diag = 2.0 * h.dot(r) + I.m * r.squaredNorm();
  for (int i = 0; i < 3; ++i) {
    o.Ibar(i, i) = A(i, i) - 2.0 * r[i] * h[i] + diag - I.m * r[i] * r[i];
    for (int l = i + 1; l < 3; ++l)
      o.Ibar(i, l) = o.Ibar(l, i) = A(i, l) - (r[i] * h[l] + h[i] * r[l]) - I.m * r[i] * r[l];
  }
  return o;
}

// RNEA with the joint rotations given.
void rnea(const RobotModel& m, const RobotState& s, const AxisRotation E[kNumLinks], const VecV& vdot,
          VecV& gen_force) {
  const Spatial v0{s.omega_body, s.v_body};
  const Vec6 g0 = m.gravityBaseAcceleration(s);
  const Spatial a0{vdot.head<3>() + g0.head<3>(), vdot.segment<3>(3) + g0.tail<3>()};
  // f = I a + v x* (I v), with I v = [Ibar w + h x v; m v - h x w].
  auto bodyForce = [](const RigidInertia& I, const Spatial& v, const Spatial& a) {
    const Vec3 n = I.Ibar * v.w + I.h.cross(v.v);
    const Vec3 l = I.m * v.v - I.h.cross(v.w);
    return Spatial{I.Ibar * a.w + I.h.cross(a.v) + v.w.cross(n) + v.v.cross(l),
                   I.m * a.v - I.h.cross(a.w) + v.w.cross(l)};
  };
  Spatial v[kNumLinks], a[kNumLinks], f[kNumLinks];
  for (int k = 0; k < kNumLinks; ++k) {
    const LinkModel& l = m.link(k);
    const Vec3& r = l.joint_location;
    const double wj = l.axis_sign * s.qd[k];
    v[k] = motionToChild(E[k], r, l.parent < 0 ? v0 : v[l.parent]);
    v[k].w[E[k].a] += wj;
    a[k] = motionToChild(E[k], r, l.parent < 0 ? a0 : a[l.parent]);
    a[k].w[E[k].a] += l.axis_sign * vdot[6 + k];
    a[k].w += crossAxis(E[k], v[k].w, wj);  // v x vJ, vJ = [wj e_a; 0]
    a[k].v += crossAxis(E[k], v[k].v, wj);
    f[k] = bodyForce(l.inertia, v[k], a[k]);
  }
  Spatial f0 = bodyForce(m.baseInertia(), v0, a0);
  for (int k = kNumLinks - 1; k >= 0; --k) {
    const LinkModel& l = m.link(k);
    gen_force[6 + k] = l.axis_sign * f[k].w[E[k].a] + l.armature * vdot[6 + k];
    const Spatial fp = forceToParent(E[k], l.joint_location, f[k]);
    Spatial& dst = l.parent < 0 ? f0 : f[l.parent];
    dst.w += fp.w;
    dst.v += fp.v;
  }
  gen_force.head<6>() = spatial::make6(f0.w, f0.v);
}

// CRBA with the joint rotations given.
void crba(const RobotModel& m, const AxisRotation E[kNumLinks], MatV& H) {
  // Composite inertias, leaves to root (parents have lower indices).
  RigidInertia Ic[kNumLinks];
  for (int k = 0; k < kNumLinks; ++k) Ic[k] = m.link(k).inertia;
  RigidInertia Ic0 = m.baseInertia();
  for (int k = kNumLinks - 1; k >= 0; --k) {
    const RigidInertia Ip = toParent(E[k], m.link(k).joint_location, Ic[k]);
    if (m.link(k).parent < 0)
      Ic0 += Ip;
    else
      Ic[m.link(k).parent] += Ip;
  }
  H.setZero();
  H.topLeftCorner<6, 6>() = Ic0.matrix();
  for (int k = 0; k < kNumLinks; ++k) {
    // F = Ic S = sg [Ibar e_a; e_a x h].
    const LinkModel& lk = m.link(k);
    const AxisRotation& Ek = E[k];
    const double sg = lk.axis_sign;
    Spatial F;
    F.w = sg * Ic[k].Ibar.col(Ek.a);
    F.v[Ek.a] = 0.0;
    F.v[Ek.j] = -sg * Ic[k].h[Ek.k];
    F.v[Ek.k] = sg * Ic[k].h[Ek.j];
    H(6 + k, 6 + k) = sg * F.w[Ek.a] + lk.armature;
    int j = k;
    while (m.link(j).parent >= 0) {
      F = forceToParent(E[j], m.link(j).joint_location, F);
      j = m.link(j).parent;
      H(6 + j, 6 + k) = H(6 + k, 6 + j) = m.link(j).axis_sign * F.w[E[j].a];
    }
    F = forceToParent(E[j], m.link(j).joint_location, F);
    const Vec6 F6 = spatial::make6(F.w, F.v);
    H.block<6, 1>(0, 6 + k) = F6;
    H.block<1, 6>(6 + k, 0) = F6.transpose();
  }
}

void jointRotations(const RobotModel& m, const RobotState& s, AxisRotation E[kNumLinks]) {
  double sn[kNumLinks], cs[kNumLinks];
  sinCosLanes<kNumLinks>(s.q.data(), sn, cs);  // four joints at a time (joint_sincos.hpp)
  for (int k = 0; k < kNumLinks; ++k) E[k].set(m.link(k), cs[k], sn[k]);
}

}  // namespace

// The four-legs-at-once versions (tree_algorithms_legs.cpp) when the legs
// share one topology (always for the robot of robot_model.cpp), else the
// link-by-link ones above.
namespace {
struct LaneTrig {
  lanes::Rot E[3];
  LaneTrig(const RobotModel& m, const RobotState& s) {
    double sn[kNumLinks], cs[kNumLinks];
    sinCosLanes<kNumLinks>(s.q.data(), sn, cs);
    legRotations(m, cs, sn, E);
  }
};
}  // namespace

void RobotModel::inverseDynamics(const RobotState& s, const VecV& vdot, VecV& gen_force) const {
  if (legs_uniform_) {
    const LaneTrig t(*this, s);
    rneaLegs(*this, s, t.E, vdot, gen_force);
    return;
  }
  AxisRotation E[kNumLinks];
  jointRotations(*this, s, E);
  rnea(*this, s, E, vdot, gen_force);
}

void RobotModel::biasForces(const RobotState& s, VecV& c) const { inverseDynamics(s, VecV::Zero(), c); }

void RobotModel::massMatrix(const RobotState& s, MatV& H) const {
  if (legs_uniform_) {
    const LaneTrig t(*this, s);
    crbaLegs(*this, t.E, H);
    return;
  }
  AxisRotation E[kNumLinks];
  jointRotations(*this, s, E);
  crba(*this, E, H);
}

void RobotModel::massMatrixAndBias(const RobotState& s, MatV& H, VecV& c) const {
  if (legs_uniform_) {  // one cos/sin per joint for both
    const LaneTrig t(*this, s);
    crbaLegs(*this, t.E, H);
    rneaLegs(*this, s, t.E, VecV::Zero(), c);
    return;
  }
  AxisRotation E[kNumLinks];
  jointRotations(*this, s, E);
  crba(*this, E, H);
  rnea(*this, s, E, VecV::Zero(), c);
}

}  // namespace omnileap::dyn
