// CRBA and RNEA with the four legs in SIMD lanes (leg_lanes.hpp): the same
// coordinate-axis rotations and closed-form composite-inertia shift as the
// link-by-link code of tree_algorithms.cpp (which documents the formulas),
// one pass per tree level instead of one per link; the trunk sums its four
// abads' lanes. Equal to the textbook 6x6 algorithms to rounding
// (tests/unit/dynamics/tree_reference_test.cpp, 1e-12).
#include "control/dynamics/tree_algorithms_legs.hpp"

namespace omnileap::dyn {

using namespace lanes;

bool buildLegLevels(const RobotModel& m, LegLevelModel level[3], LegLanes foot[3]) {
  bool uniform = true;
  for (int lv = 0; lv < 3; ++lv) {
    LegLevelModel& lm = level[lv];
    lm.axis = m.link(lv).axis_index;
    lm.sign = m.link(lv).axis_sign;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const LinkModel& l = m.link(3 * leg + lv);
      const int parent = lv == 0 ? -1 : 3 * leg + lv - 1;
      if (l.parent != parent || l.axis_index != lm.axis || l.axis_sign != lm.sign) uniform = false;
      const Mat3& Ib = l.inertia.Ibar;
      for (int i = 0; i < 3; ++i) {
        lm.r[i][leg] = l.joint_location[i];
        lm.h[i][leg] = l.inertia.h[i];
        foot[i][leg] = m.footOffset(leg)[i];
      }
      lm.m[leg] = l.inertia.m;
      lm.I[0][leg] = Ib(0, 0), lm.I[1][leg] = Ib(1, 1), lm.I[2][leg] = Ib(2, 2);
      lm.I[3][leg] = Ib(0, 1), lm.I[4][leg] = Ib(0, 2), lm.I[5][leg] = Ib(1, 2);
      lm.armature[leg] = l.armature;
    }
  }
  return uniform;
}

void legRotations(const RobotModel& m, const double* c, const double* s, Rot E[3]) {
  // th = -axis_sign q: cos th = cos q, sin th = -axis_sign sin q.
  for (int lv = 0; lv < 3; ++lv) E[lv] = {gatherLevel(c, lv), -m.legLevel(lv).sign * gatherLevel(s, lv)};
}

namespace {

struct RigidLanes {  // a rigid inertia per lane: m, h = m c, Ibar about the origin
  L m;
  V3 h;
  S6 I;
};

RigidLanes linkInertia(const LegLevelModel& lm) {
  RigidLanes o;
  o.m = lm.m;
  o.h = lanesOf(lm.h);
  for (int i = 0; i < 6; ++i) o.I.d[i] = lm.I[i];
  return o;
}

// The rigid inertia I (child frame) in the parent frame (tree_algorithms.cpp's toParent).
template <int AX>
RigidLanes toParent(const Rot& e, const V3& r, const RigidLanes& I) {
  RigidLanes o;
  o.m = I.m;
  const V3 h = Ax<AX>::toParent(e, I.h);
  o.h = h + I.m * r;
  S6 A;
  Ax<AX>::congruenceSymmetric(e, I.I, A);
  const L diag = 2.0 * dot(h, r) + I.m * dot(r, r);
  for (int i = 0; i < 3; ++i) {
    o.I.at(i, i) = A.at(i, i) - 2.0 * r[i] * h[i] + diag - I.m * r[i] * r[i];
    for (int l = i + 1; l < 3; ++l) o.I.at(i, l) = A.at(i, l) - (r[i] * h[l] + h[i] * r[l]) - I.m * r[i] * r[l];
  }
  return o;
}

void add(RigidLanes& a, const RigidLanes& b) {
  a.m += b.m;
  a.h += b.h;
  for (int i = 0; i < 6; ++i) a.I.d[i] += b.I.d[i];
}

template <int AX>
Mo forceToParentAx(const Rot& e, const V3& r, const Mo& f) {
  return Ax<AX>::forceToParent(e, r, f);
}
Mo forceToParent(int ax, const Rot& e, const V3& r, const Mo& f) {
  Mo o;
#define OMNILEAP_CALL(AX) o = forceToParentAx<AX>(e, r, f)
  OMNILEAP_LANE_AXIS_DISPATCH(ax, OMNILEAP_CALL)
#undef OMNILEAP_CALL
  return o;
}

// f = I a + v x* (I v), I v = [Ibar w + h x v; m v - h x w].
Mo bodyForce(const RigidLanes& I, const Mo& v, const Mo& a) {
  auto Ib = [&](const V3& x) {
    V3 y;
    for (int i = 0; i < 3; ++i) y[i] = I.I.at(i, 0) * x[0] + I.I.at(i, 1) * x[1] + I.I.at(i, 2) * x[2];
    return y;
  };
  const V3 n = Ib(v.w) + cross(I.h, v.v);
  const V3 l = I.m * v.v - cross(I.h, v.w);
  return {Ib(a.w) + cross(I.h, a.v) + cross(v.w, n) + cross(v.v, l), I.m * a.v - cross(I.h, a.w) + cross(v.w, l)};
}

}  // namespace

void crbaLegs(const RobotModel& m, const Rot E[3], MatV& H) {
  // Composite inertias, knees into hips into abads; the abads into the trunk.
  RigidLanes Ic[3];
  for (int lv = 0; lv < 3; ++lv) Ic[lv] = linkInertia(m.legLevel(lv));
  RigidLanes up;
  for (int lv = 2; lv >= 0; --lv) {
    const LegLevelModel& lm = m.legLevel(lv);
#define OMNILEAP_CALL(AX) up = toParent<AX>(E[lv], lanesOf(lm.r), Ic[lv])
    OMNILEAP_LANE_AXIS_DISPATCH(lm.axis, OMNILEAP_CALL)
#undef OMNILEAP_CALL
    if (lv > 0) add(Ic[lv - 1], up);
  }
  spatial::RigidInertia Ic0 = m.baseInertia();
  Ic0.m += laneSum(up.m);
  for (int i = 0; i < 3; ++i) {
    Ic0.h[i] += laneSum(up.h[i]);
    for (int l = 0; l < 3; ++l) Ic0.Ibar(i, l) += laneSum(up.I.at(i, l));
  }
  H.setZero();
  H.topLeftCorner<6, 6>() = Ic0.matrix();
  for (int lv = 0; lv < 3; ++lv) {
    // F = Ic S = sg [Ibar e_a; e_a x h], carried up to the trunk; the
    // entries of the leg's own ancestors are sg_p F_w[a_p] on the way.
    const LegLevelModel& lm = m.legLevel(lv);
    const int a = lm.axis, j = (a + 1) % 3, k = (a + 2) % 3;
    const double sg = lm.sign;
    Mo F;
    for (int i = 0; i < 3; ++i) F.w[i] = sg * Ic[lv].I.at(i, a);
    F.v[a].setZero();
    F.v[j] = -sg * Ic[lv].h[k];
    F.v[k] = sg * Ic[lv].h[j];
    const L diag = sg * F.w[a] + lm.armature;
    for (int leg = 0; leg < kNumLegs; ++leg) H(6 + 3 * leg + lv, 6 + 3 * leg + lv) = diag[leg];
    for (int p = lv; p >= 0; --p) {
      const LegLevelModel& lp = m.legLevel(p);
      F = forceToParent(lp.axis, E[p], lanesOf(lp.r), F);
      if (p == 0) break;
      const LegLevelModel& lpp = m.legLevel(p - 1);
      const L hv = lpp.sign * F.w[lpp.axis];
      for (int leg = 0; leg < kNumLegs; ++leg)
        H(6 + 3 * leg + p - 1, 6 + 3 * leg + lv) = H(6 + 3 * leg + lv, 6 + 3 * leg + p - 1) = hv[leg];
    }
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const int col = 6 + 3 * leg + lv;
      for (int i = 0; i < 3; ++i) {
        H(i, col) = H(col, i) = F.w[i][leg];
        H(3 + i, col) = H(col, 3 + i) = F.v[i][leg];
      }
    }
  }
}

void rneaLegs(const RobotModel& m, const RobotState& s, const Rot E[3], const VecV& vdot, VecV& gen_force) {
  const Vec6 g0 = m.gravityBaseAcceleration(s);
  const Vec3 a0w = vdot.head<3>() + g0.head<3>(), a0v = vdot.segment<3>(3) + g0.tail<3>();
  const Mo v0{broadcast(s.omega_body), broadcast(s.v_body)};
  const Mo a0{broadcast(a0w), broadcast(a0v)};
  Mo v[3], a[3], f[3];
  L qdd[3];
  for (int lv = 0; lv < 3; ++lv) {
    const LegLevelModel& lm = m.legLevel(lv);
    const V3 r = lanesOf(lm.r);
    const L wj = lm.sign * gatherLevel(s.qd.data(), lv);
    qdd[lv] = gatherLevel(vdot.data() + 6, lv);
    const Mo& vp = lv == 0 ? v0 : v[lv - 1];
    const Mo& ap = lv == 0 ? a0 : a[lv - 1];
#define OMNILEAP_CALL(AX)                                  \
  v[lv] = Ax<AX>::motionToChild(E[lv], r, vp);             \
  v[lv].w[AX] += wj;                                       \
  a[lv] = Ax<AX>::motionToChild(E[lv], r, ap);             \
  a[lv].w[AX] += lm.sign * qdd[lv];                        \
  a[lv].w += Ax<AX>::crossAxis(v[lv].w, wj);               \
  a[lv].v += Ax<AX>::crossAxis(v[lv].v, wj);
    OMNILEAP_LANE_AXIS_DISPATCH(lm.axis, OMNILEAP_CALL)
#undef OMNILEAP_CALL
    f[lv] = bodyForce(linkInertia(lm), v[lv], a[lv]);
  }
  Mo up;
  for (int lv = 2; lv >= 0; --lv) {
    const LegLevelModel& lm = m.legLevel(lv);
    const L g = lm.sign * f[lv].w[lm.axis] + lm.armature * qdd[lv];
    for (int leg = 0; leg < kNumLegs; ++leg) gen_force[6 + 3 * leg + lv] = g[leg];
    up = forceToParent(lm.axis, E[lv], lanesOf(lm.r), f[lv]);
    if (lv > 0) {
      f[lv - 1].w += up.w;
      f[lv - 1].v += up.v;
    }
  }
  // The trunk's own force (scalar) plus its four abads'.
  const spatial::RigidInertia& I0 = m.baseInertia();
  const Vec3& w0 = s.omega_body;
  const Vec3& u0 = s.v_body;
  const Vec3 n = I0.Ibar * w0 + I0.h.cross(u0);
  const Vec3 l = I0.m * u0 - I0.h.cross(w0);
  const Vec3 fw = I0.Ibar * a0w + I0.h.cross(a0v) + w0.cross(n) + u0.cross(l);
  const Vec3 fv = I0.m * a0v - I0.h.cross(a0w) + w0.cross(l);
  for (int i = 0; i < 3; ++i) {
    gen_force[i] = fw[i] + laneSum(up.w[i]);
    gen_force[3 + i] = fv[i] + laneSum(up.v[i]);
  }
}

}  // namespace omnileap::dyn
