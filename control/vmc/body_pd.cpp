#include "control/vmc/body_pd.hpp"

#include "control/vmc/so3_log.hpp"

namespace omnileap::vmc {

BodyPdGains bodyPdGains(const config::VmcParams& v, const config::SrbModel& srb, double gravity) {
  BodyPdGains k;
  k.kp_p = Vec3(v.kp_p[0], v.kp_p[1], v.kp_p[2]);
  k.kd_p = Vec3(v.kd_p[0], v.kd_p[1], v.kd_p[2]);
  k.kp_w = Vec3(v.kp_w[0], v.kp_w[1], v.kp_w[2]);
  k.kd_w = Vec3(v.kd_w[0], v.kd_w[1], v.kd_w[2]);
  k.mass = srb.mass;
  k.inertia_diag = toVec3(srb.inertia_diag);
  k.gravity = gravity;
  return k;
}

Vec3 comAccelerationRef(const BodyPdGains& k, const Vec3& p_ref, const Vec3& v_ref, const Vec3& p,
                        const Vec3& v) {
  return k.kp_p.cwiseProduct(p_ref - p) + k.kd_p.cwiseProduct(v_ref - v);
}

Vec3 attitudeAccelerationRef(const BodyPdGains& k, const Mat3& R_ref, const Vec3& omega_ref_body,
                             const Mat3& R, const Vec3& omega_body) {
  const Mat3 E = R_ref.transpose() * R;          // Exp(theta)
  const Vec3 e_R = -so3Log(E);                   // log(R^T R_r)^vee = -theta
  const Vec3 omega_ref_here = E.transpose() * omega_ref_body;
  return k.kp_w.cwiseProduct(e_R) + k.kd_w.cwiseProduct(omega_ref_here - omega_body);
}

Vec6 desiredWrench(const BodyPdGains& k, const Mat3& R, const Vec3& a_ref,
                   const Vec3& wdot_ref_body) {
  Vec6 N;
  N.head<3>() = k.mass * a_ref;
  N[2] += k.mass * k.gravity;  // - m g_vec, g_vec = (0, 0, -g)
  N.tail<3>().noalias() = R * k.inertia_diag.cwiseProduct(wdot_ref_body);
  return N;
}

}  // namespace omnileap::vmc
