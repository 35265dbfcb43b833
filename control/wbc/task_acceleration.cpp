#include "control/wbc/task_acceleration.hpp"

#include <cmath>

namespace omnileap::wbc {

BaseTaskGains baseTaskGains(const config::WbcParams& p) {
  BaseTaskGains g;
  g.kp_pos = Vec3(p.kp_pos[0], p.kp_pos[1], p.kp_pos[2]);
  g.kd_pos = Vec3(p.kd_pos[0], p.kd_pos[1], p.kd_pos[2]);
  g.kp_ori = Vec3(p.kp_ori[0], p.kp_ori[1], p.kp_ori[2]);
  g.kd_ori = Vec3(p.kd_ori[0], p.kd_ori[1], p.kd_ori[2]);
  return g;
}

Vec3 attitudeError(const Mat3& R, double yaw) {
  const Quat q_ref(Eigen::AngleAxisd(yaw, Vec3::UnitZ()));
  Quat q_err = q_ref * Quat(R).conjugate();  // R_ref R^T, world frame
  if (q_err.w() < 0.0) q_err.coeffs() = -q_err.coeffs();  // shortest way round
  const Vec3 u = q_err.vec();
  const double s = u.norm();
  // angle = 2 atan2(s, w); near zero the rotation vector is 2 u (1 + s^2/3 w^2 ...).
  if (s < 1e-12) return 2.0 * u;
  return (2.0 * std::atan2(s, q_err.w()) / s) * u;
}

Vec6 baseTaskAcceleration(const dyn::RobotState& s, const Mat3& R, const Vec3& p_ref,
                          const Vec3& v_ref, double yaw_ref, const BaseTaskGains& g) {
  const Vec3 omega_world = R * s.omega_body;
  const Vec3 v_world = R * s.v_body;
  const Vec3 alpha_world =
      g.kp_ori.cwiseProduct(attitudeError(R, yaw_ref)) - g.kd_ori.cwiseProduct(omega_world);
  const Vec3 a_world = g.kp_pos.cwiseProduct(p_ref - s.position) + g.kd_pos.cwiseProduct(v_ref - v_world);
  Vec6 out;
  out.head<3>() = R.transpose() * alpha_world;
  out.tail<3>() = R.transpose() * a_world - s.omega_body.cross(s.v_body);
  return out;
}

bool solveLegAcceleration(const Mat3& J_leg, const Vec3& rhs, double min_det, double damping,
                          Vec3& qdd) {
  if (std::abs(J_leg.determinant()) >= min_det) {
    qdd = J_leg.inverse() * rhs;
    return true;
  }
  // Damped least squares: min |J qdd - rhs|^2 + damping^2 |qdd|^2.
  const Mat3 JtJ = J_leg.transpose() * J_leg + damping * damping * Mat3::Identity();
  qdd = JtJ.inverse() * (J_leg.transpose() * rhs);
  return false;
}

}  // namespace omnileap::wbc
