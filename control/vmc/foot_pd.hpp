// The Cartesian foot PD of the VMC's torque command (paper eq. 6):
//     tau_i += J_i^T F_i,   F_i = kcp (p_ref - p) + kcd (pdot_ref - pdot)
// with p, pdot the foot relative to the body origin in the body frame
// (pdot = J_i qdot_i) and F_i the force the leg applies at the foot, body
// frame, per-axis gains.
//
// A foot in contact should stay where it is on the ground. A world-fixed
// point at body-frame position p_f moves, as seen from the body, with
//     pdot_ref = -(R^T v + omega x p_f)
// (from d/dt (p + R p_f) = v + R (omega x p_f) + R pdot_f = 0), so
// pdot - pdot_ref is the foot's slip velocity and kcd (pdot_ref - pdot)
// opposes it: with Table I (kcp = 0, kcd = 15) it damps foot slip.
#pragma once

#include "interface/types.hpp"

namespace omnileap::vmc {

struct CartesianGains {
  Vec3 kcp;  // N/m, body axes
  Vec3 kcd;  // N s/m, body axes
};

// Body-frame velocity of a world-fixed point at body-frame position p_f.
// R world<-body, v world-frame body velocity, omega body-frame angular rate.
inline Vec3 stanceFootVelocityRef(const Mat3& R, const Vec3& v_world, const Vec3& omega_body,
                                  const Vec3& p_f) {
  return -(R.transpose() * v_world + omega_body.cross(p_f));
}

// F = kcp (p_ref - p) + kcd (pdot_ref - pdot), body frame.
inline Vec3 cartesianPdForce(const CartesianGains& k, const Vec3& p_ref, const Vec3& pdot_ref,
                             const Vec3& p, const Vec3& pdot) {
  return k.kcp.cwiseProduct(p_ref - p) + k.kcd.cwiseProduct(pdot_ref - pdot);
}

}  // namespace omnileap::vmc
