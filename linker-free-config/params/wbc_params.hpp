// Parameters of the wbc module (control/wbc/, the whole-body landing
// controller): types and Mini Cheetah defaults, namespace omnileap::config.
// Owned by that module; see module_params.hpp and control/wbc/README.md for
// the formulation these numbers enter.
#pragma once

#include "linker-free-config/params/config_types.hpp"

namespace omnileap::config {

struct WbcParams {
  // Body position task (world frame, per axis x, y, z): a = kp (p_ref - p) + kd (v_ref - v).
  double kp_pos[3];   // 1/s^2
  double kd_pos[3];   // 1/s
  // Body orientation task (world frame, per axis): alpha = kp e_R - kd omega,
  // e_R the rotation vector from the body attitude to (roll 0, pitch 0, yaw_ref).
  double kp_ori[3];   // 1/s^2
  double kd_ori[3];   // 1/s
  // QP weights: delta_fb (angular x y z, linear x y z; (rad/s^2)^-2, (m/s^2)^-2)
  // and f - f_ref (per force component, N^-2). The ratio (1e7) makes the
  // commanded base acceleration a soft high priority: delta_fb only becomes
  // non-zero when the friction pyramid or the normal-force bounds forbid the
  // forces that would realise it; f_ref only resolves the force redundancy
  // (standing: delta_fb ~ 4e-7, the weight carried to 4e-10 relative).
  double w_delta[6];
  double w_force;
  // Contact model: friction pyramid |f_x|, |f_y| <= mu f_z and f_min <= f_z <= f_max (N).
  double mu;
  double f_min;
  double f_max;
  // Joint PD sent with tau_ff (N m/rad, N m s/rad; abad, hip, knee), for legs
  // in contact and legs in the air.
  double kp_stance[kJointsPerLeg];
  double kd_stance[kJointsPerLeg];
  double kp_swing[kJointsPerLeg];
  double kd_swing[kJointsPerLeg];
  // Damping-only command on bad input (kp 0, tau 0), N m s/rad.
  double kd_damping;
  // |det| (m^3) of a stance leg's 3x3 foot Jacobian below which the
  // contact-consistent joint acceleration uses a damped least-squares inverse
  // with damping jacobian_damping (m) instead of the exact solve.
  double min_leg_jacobian_det;
  double jacobian_damping;
  // Rotation sanity: max |(q.norm())^2 - 1| of the state's quaternion before it is
  // renormalised; larger -> bad input.
  double quat_norm_tolerance;
  // Iteration bound given to the QP solver (0: the solver's default).
  int qp_max_iterations;
  // Rate the controller is designed for (paper Sec. III-C), Hz. The caller runs it.
  double rate_hz;
  // Put the joint torque limits into the QP (12 more rows: tau is affine in
  // f once delta_fb is eliminated) so the forces respect what the actuators
  // can do; when that QP is not optimal the 12 x 20 one is solved and the
  // torques are clamped. false: always the 12 x 20 QP + clamp.
  bool torque_limits_in_qp;
  // The torque rows use tau_max (1 - torque_margin) so rounding never trips the clamp.
  double torque_margin;
  // true: a stance leg's PD reference is the IK of its foot seen from the
  // body at the reference pose (p_ref, Rz(yaw_ref)), so the PD agrees with the
  // base task at the goal; legs in the air use ref.q_posture. false:
  // ref.q_posture for every leg (the PD then fights the task wherever the
  // feet did not land at the posture's footprint).
  bool stance_ik_reference;
};

constexpr WbcParams makeWbc() {
  WbcParams p{};
  setAll(p.kp_pos, 60.0, 60.0, 120.0);
  setAll(p.kd_pos, 12.0, 12.0, 20.0);
  setAll(p.kp_ori, 150.0, 150.0, 60.0);
  setAll(p.kd_ori, 20.0, 20.0, 12.0);
  setAll(p.w_delta, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0);
  p.w_force = 1e-7;
  p.mu = 0.5;
  p.f_min = 5.0;
  p.f_max = 250.0;
  setAll(p.kp_stance, 6.0, 6.0, 6.0);
  setAll(p.kd_stance, 0.3, 0.3, 0.3);
  setAll(p.kp_swing, 20.0, 20.0, 20.0);
  setAll(p.kd_swing, 0.6, 0.6, 0.6);
  p.kd_damping = 1.0;
  p.min_leg_jacobian_det = 1e-4;
  p.jacobian_damping = 0.02;
  p.quat_norm_tolerance = 0.1;
  p.qp_max_iterations = 0;
  p.rate_hz = 500.0;
  p.torque_limits_in_qp = true;
  p.torque_margin = 1e-6;
  p.stance_ik_reference = true;
  return p;
}
inline constexpr WbcParams kWbc = makeWbc();

}  // namespace omnileap::config
