#include "control/vmc/virtual_model_controller.hpp"

#include <cmath>

namespace omnileap::vmc {

const char* toString(VmcStatus s) {
  switch (s) {
    case VmcStatus::kOk: return "ok";
    case VmcStatus::kQpFallback: return "qp_fallback";
    case VmcStatus::kBadInput: return "bad_input";
  }
  return "unknown";
}

VirtualModelController::VirtualModelController()
    : VirtualModelController(config::kVmc, config::kSrb, config::kVmcExtra) {}

VirtualModelController::VirtualModelController(const config::VmcParams& vmc,
                                               const config::SrbModel& srb,
                                               const config::VmcExtraParams& extra)
    : body_gains_(bodyPdGains(vmc, srb, config::kRobot.gravity)),
      weights_(grfQpWeights(vmc)),
      extra_(extra),
      com_offset_(extra.com_offset_body[0], extra.com_offset_body[1], extra.com_offset_body[2]) {
  // The attitude gains are the extra parameters', not Table I's (vmc_extra_params.hpp).
  body_gains_.kp_w = Vec3(extra.attitude_kp_w[0], extra.attitude_kp_w[1], extra.attitude_kp_w[2]);
  body_gains_.kd_w = Vec3(extra.attitude_kd_w[0], extra.attitude_kd_w[1], extra.attitude_kd_w[2]);
  cartesian_.kcp = Vec3(vmc.kcp[0], vmc.kcp[1], vmc.kcp[2]);
  cartesian_.kcd = Vec3(vmc.kcd[0], vmc.kcd[1], vmc.kcd[2]);
  for (int i = 0; i < 4; ++i) {
    legs_[i] = kin::legParams(i);
    anchor_world_[i].setZero();
  }
  problem_.H.setIdentity();
  problem_.g.setZero();
  setGrfConstraintMatrix(weights_, problem_);
  const bool none[4] = {false, false, false, false};
  setGrfBounds(weights_, none, problem_);
  solution_.x.setZero();
  solution_.y.setZero();
  if (extra_.qp_max_iterations > 0) solver_.setMaxIterations(extra_.qp_max_iterations);
}

void VirtualModelController::reset() {
  for (bool& a : anchored_) a = false;
}

bool VirtualModelController::inputValid(const VmcInput& in) const {
  if (!(in.body.R.allFinite() && in.body.p.allFinite() && in.body.v.allFinite() &&
        in.body.omega_body.allFinite() && in.ref.R.allFinite() && in.ref.p.allFinite() &&
        in.ref.v.allFinite() && in.ref.omega_body.allFinite() && in.q.allFinite() &&
        in.qd.allFinite()))
    return false;
  const Mat3 I = Mat3::Identity();
  const double tol = extra_.rotation_tolerance;
  if ((in.body.R.transpose() * in.body.R - I).cwiseAbs().maxCoeff() > tol) return false;
  if ((in.ref.R.transpose() * in.ref.R - I).cwiseAbs().maxCoeff() > tol) return false;
  // det +1 (not a reflection): orthonormal columns with a positive triple product.
  if (in.body.R.determinant() <= 0.0 || in.ref.R.determinant() <= 0.0) return false;
  return true;
}

void VirtualModelController::capHorizontalDemand(Vec3& a_ref) const {
  const double support = a_ref.z() + config::kRobot.gravity;
  const double cap = extra_.horizontal_friction_fraction * weights_.mu * (support > 0.0 ? support : 0.0);
  const double h = std::sqrt(a_ref.x() * a_ref.x() + a_ref.y() * a_ref.y());
  if (h > cap) {
    const double k = h > 0.0 ? cap / h : 0.0;
    a_ref.x() *= k;
    a_ref.y() *= k;
  }
}

VmcStatus VirtualModelController::compute(const VmcInput& in, VmcOutput& out) {
  if (!inputValid(in)) {
    out.f_world.setZero();
    out.tau.setZero();
    out.tau_ff.setZero();
    out.wrench_desired.setZero();
    out.wrench_achieved.setZero();
    out.a_ref.setZero();
    out.wdot_ref.setZero();
    out.qp_status = qp::QpStatus::kBadInput;
    out.qp_iterations = 0;
    out.status = VmcStatus::kBadInput;
    reset();
    return out.status;
  }
  const Mat3& R = in.body.R;

  // Kinematics: foot in the body frame, its Jacobian, r_i in world axes
  // from the body origin (foot points) and from the CoM (moment arms).
  Vec3 p_body[4], r_world[4], r_com[4];
  Mat3 J[4];
  int n_contact = 0;
  // Jc[i], c_body[i]: the contact point of the foot sphere and the Jacobian
  // of the shank's material point there: the ground force acts at c.
  Mat3 Jc[4];
  Vec3 c_body[4];
  for (int i = 0; i < 4; ++i) {
    Vec3 p_leg;
    const Vec3 q = in.q.segment<3>(3 * i);
    kin::footPositionAndJacobian(legs_[i], q, p_leg, J[i]);
    p_body[i] = legs_[i].abad_location + p_leg;
    kin::footContactPoint(p_body[i], J[i], std::cos(q[0]), std::sin(q[0]), R, config::kRobot.leg.foot_radius,
                          c_body[i], Jc[i]);
    r_world[i].noalias() = R * p_body[i];
    r_com[i].noalias() = R * (c_body[i] - com_offset_);
    n_contact += in.contact[i] ? 1 : 0;
  }

  // Virtual spring-dampers -> desired wrench.
  out.a_ref = comAccelerationRef(body_gains_, in.ref.p, in.ref.v, in.body.p, in.body.v);
  out.a_ref += extra_.accel_feedforward * in.ref.a;
  capHorizontalDemand(out.a_ref);
  out.wdot_ref =
      attitudeAccelerationRef(body_gains_, in.ref.R, in.ref.omega_body, R, in.body.omega_body);
  out.wrench_desired = desiredWrench(body_gains_, R, out.a_ref, out.wdot_ref);

  // Force distribution.
  out.status = VmcStatus::kOk;
  if (n_contact == 0) {
    out.f_world.setZero();
    out.qp_status = qp::QpStatus::kOptimal;
    out.qp_iterations = 0;
  } else {
    bool same = bounds_valid_;
    for (int i = 0; i < 4; ++i) same = same && (bounds_contact_[i] == in.contact[i]);
    if (!same) {
      setGrfBounds(weights_, in.contact, problem_);
      for (int i = 0; i < 4; ++i) bounds_contact_[i] = in.contact[i];
      bounds_valid_ = true;
    }
    setGrfCost(weights_, R, r_com, Jc, in.contact, out.wrench_desired, problem_);
    out.qp_status = solver_.solve(problem_, solution_);
    out.qp_iterations = solution_.iterations;
    const bool usable = out.qp_status == qp::QpStatus::kOptimal && solution_.x.allFinite() &&
                        coneViolation(weights_, in.contact, solution_.x) <=
                            extra_.qp_feasibility_tolerance;
    if (usable) {
      out.f_world = solution_.x;
      clipIntoCone(weights_, in.contact, out.f_world);
    } else {
      fallbackForces(weights_, in.contact, out.wrench_desired, out.f_world);
      out.status = VmcStatus::kQpFallback;
    }
  }
  out.wrench_achieved = wrenchOf(r_com, out.f_world);

  // Torques: -J^T R^T f plus the Cartesian PD through J^T.
  const Mat3 Rt = R.transpose();
  for (int i = 0; i < 4; ++i) {
    const Vec3 f_body = Rt * out.f_world.segment<3>(3 * i);
    const Vec3 tau_ff = -Jc[i].transpose() * f_body;
    const Vec3 pdot = J[i] * in.qd.segment<3>(3 * i);
    Vec3 p_ref = p_body[i], pdot_ref = Vec3::Zero();
    if (in.contact[i]) {
      if (!anchored_[i]) {
        anchor_world_[i] = in.body.p + r_world[i];
        anchored_[i] = true;
      }
      p_ref = Rt * (anchor_world_[i] - in.body.p);
      pdot_ref = stanceFootVelocityRef(R, in.body.v, in.body.omega_body, p_body[i]);
    } else {
      // Swing foot: no target here (the flight controller owns swing legs);
      // the D term damps the foot's motion relative to the body.
      anchored_[i] = false;
    }
    const Vec3 F = cartesianPdForce(cartesian_, p_ref, pdot_ref, p_body[i], pdot);
    out.tau_ff.segment<3>(3 * i) = tau_ff;
    out.tau.segment<3>(3 * i) = tau_ff + J[i].transpose() * F;
  }
  return out.status;
}

}  // namespace omnileap::vmc
