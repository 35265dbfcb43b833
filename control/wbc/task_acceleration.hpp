// The kinematic half of the landing WBC: the commanded generalized
// acceleration vdot_cmd = [omegadot_body; vdot_body; qdd] from
//  - the base orientation task: rotation vector e_R (world frame) from the
//    body attitude R to R_ref = Rz(yaw_ref) (roll = pitch = 0),
//        alpha_world = kp_ori e_R - kd_ori omega_world,
//        omegadot_body = R^T alpha_world
//    (exact: d/dt(R omega_body) = R omegadot_body);
//  - the base position task: a_world = kp_pos (p_ref - p) + kd_pos (v_ref - R v_body),
//        vdot_body = R^T a_world - omega_body x v_body
//    (the base part of vdot is d/dt of the BODY-frame coordinates, see
//    control/dynamics/robot_model.hpp);
//  - the contact task, leg by leg: a stance foot does not accelerate,
//        J_i,fb vdot_fb + J_i,leg qdd_i + Jdot_i v = 0,
//    solved for qdd_i with the 3x3 leg block (damped least squares near a
//    singular leg). Legs in the air get qdd_i = 0 (their joint PD holds the
//    posture).
// With full-rank stance legs, every base acceleration has exactly one
// contact-consistent joint acceleration, so this equals WBIC's prioritised
// null-space projection (contact first, then the base tasks): no task is
// traded against another.
#pragma once

#include "control/dynamics/robot_model.hpp"
#include "omnileap_config.hpp"

namespace omnileap::wbc {

struct BaseTaskGains {
  Vec3 kp_pos, kd_pos, kp_ori, kd_ori;
};
BaseTaskGains baseTaskGains(const config::WbcParams& p);

// Rotation vector (axis * angle, angle in [0, pi]) of the world-frame
// rotation that takes the attitude R to Rz(yaw).
Vec3 attitudeError(const Mat3& R, double yaw);

// Base part [omegadot_body; vdot_body] of vdot_cmd. R = world <- body.
Vec6 baseTaskAcceleration(const dyn::RobotState& s, const Mat3& R, const Vec3& p_ref,
                          const Vec3& v_ref, double yaw_ref, const BaseTaskGains& g);

// qdd of one stance leg that keeps its foot still: J_leg qdd = rhs, with
// J_leg the 3x3 joint block of the world-frame foot Jacobian. Returns false
// when the damped inverse was used (|det J_leg| < min_det).
bool solveLegAcceleration(const Mat3& J_leg, const Vec3& rhs, double min_det, double damping,
                          Vec3& qdd);

}  // namespace omnileap::wbc
