// Closed-form leg kinematics on the joints' cos/sin: the foot relative to
// the abad joint (body axes) and its 3x3 joint Jacobian, the same formulas
// as kin::footPositionAndJacobian (control/kinematics) with hip + knee by
// the angle-sum identities, so a caller that already has cos q and sin q of
// every joint (dyn::sinCosLanes: the simulator each physics step, the
// whole-body controller each tick) computes no sincos here. Equal to
// kin::footPositionAndJacobian to rounding (tests/unit/dynamics).
#pragma once

#include "control/kinematics/leg_kinematics.hpp"

namespace omnileap::dyn {

struct LegTrig {   // of one leg
  double s0, c0;   // abad
  double s1, c1;   // hip
  double s12, c12; // hip + knee
};

// c[j], s[j]: cos and sin of joint j (0..11).
inline LegTrig legTrig(const double* c, const double* s, int leg) {
  const int j = 3 * leg;
  LegTrig t;
  t.s0 = s[j], t.c0 = c[j];
  t.s1 = s[j + 1], t.c1 = c[j + 1];
  t.s12 = s[j + 1] * c[j + 2] + c[j + 1] * s[j + 2];
  t.c12 = c[j + 1] * c[j + 2] - s[j + 1] * s[j + 2];
  return t;
}

// p = Rx(q_abad) u, u = (l2 s1 + l3 s12, side l1, -l2 c1 - l3 c12).
inline void footPositionAndJacobian(const kin::LegParams& p, const LegTrig& t, Vec3& pos, Mat3& J) {
  const double d = p.side * p.l1;
  const double xa = p.l2 * t.s1 + p.l3 * t.s12;
  const double za = -p.l2 * t.c1 - p.l3 * t.c12;
  pos << xa, t.c0 * d - t.s0 * za, t.s0 * d + t.c0 * za;
  // Columns: d/dq_abad = (0, -p_z, p_y); hip and knee: the planar
  // derivatives rotated by Rx(q_abad).
  const double dx1 = p.l2 * t.c1 + p.l3 * t.c12, dz1 = xa;
  const double dx2 = p.l3 * t.c12, dz2 = p.l3 * t.s12;
  J << 0.0, dx1, dx2,                      //
      -pos[2], -t.s0 * dz1, -t.s0 * dz2,   //
      pos[1], t.c0 * dz1, t.c0 * dz2;
}

}  // namespace omnileap::dyn
