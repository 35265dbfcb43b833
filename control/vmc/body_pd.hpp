// The virtual springs and dampers on the single rigid body (paper Sec. III-B,
// eq. 1) and the wrench the feet must supply to realise them.
//
// CoM (world frame, per-axis gains):
//     a_ref = kp_p (p_r - p) + kd_p (v_r - v)
// No planner acceleration is fed forward (the paper: the PD alone forms the
// reference acceleration, for better tracking while preparing the jump).
//
// Attitude (body frame, per-axis gains). Write R = R_r Exp(theta): theta is
// the rotation that takes the reference to the actual attitude, in body
// coordinates, and for small errors d(theta)/dt = omega - omega_r. The
// paper's e_R = log(R_r^T R)^vee equals +theta, so "kp e_R" with a positive
// gain would push the body further away. We therefore use
//     e_R = log(R^T R_r)^vee = -theta
//     wdot_ref = kp_w e_R + kd_w (E^T omega_r - omega),   E = R_r^T R
// which for small errors is theta'' = -kp theta - kd theta': a restoring
// spring and a damper. E^T omega_r is the reference angular velocity seen in
// the current body frame (Lee, Leok & McClamroch's e_omega); it equals
// omega_r when the attitude error is zero.
//
// Wrench (world frame, about the body origin, which the SRB model uses as
// its CoM), from m p'' = sum f_i + m g_vec with g_vec = (0, 0, -g):
//     N = [ m (a_ref - g_vec) ;  R I_B wdot_ref ]
// R I_B wdot_ref = (R I_B R^T)(R wdot_ref): the world inertia times the world
// angular acceleration. The gyroscopic term omega x I omega is left out, as
// in the paper.
#pragma once

#include "interface/types.hpp"

namespace omnileap::vmc {

struct BodyPdGains {
  Vec3 kp_p, kd_p;   // CoM
  Vec3 kp_w, kd_w;   // attitude
  double mass;       // kg
  Vec3 inertia_diag; // SRB inertia, body frame, kg m^2
  double gravity;    // m/s^2, magnitude
};

// Gains of a Table I parameter set and an SRB model (defaults: config::kVmc,
// config::kSrb, config::kRobot.gravity).
BodyPdGains bodyPdGains(const config::VmcParams& vmc = config::kVmc,
                        const config::SrbModel& srb = config::kSrb,
                        double gravity = config::kRobot.gravity);

// a_ref (world frame).
Vec3 comAccelerationRef(const BodyPdGains& k, const Vec3& p_ref, const Vec3& v_ref, const Vec3& p,
                        const Vec3& v);

// wdot_ref in the body frame. R, R_ref: world <- body; omega, omega_ref in
// their own body frames.
Vec3 attitudeAccelerationRef(const BodyPdGains& k, const Mat3& R_ref, const Vec3& omega_ref_body,
                             const Mat3& R, const Vec3& omega_body);

// N = [m (a_ref - g_vec); R I_B wdot_ref_body], world frame.
Vec6 desiredWrench(const BodyPdGains& k, const Mat3& R, const Vec3& a_ref,
                   const Vec3& wdot_ref_body);

}  // namespace omnileap::vmc
