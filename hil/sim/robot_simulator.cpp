#include "hil/sim/robot_simulator.hpp"

#include <cmath>
#include <limits>

#include "control/dynamics/leg_trig_kinematics.hpp"
#include "hil/model/articulated_body.hpp"
#include "hil/sim/lane_tanh.hpp"

namespace omnileap::hil {

namespace {

bool commandFinite(const JointCommand& c) {
  return std::isfinite(c.q_ref) && std::isfinite(c.qd_ref) && std::isfinite(c.kp) && std::isfinite(c.kd) &&
         std::isfinite(c.tau_ff);
}

// Knee joint in the body frame and its Jacobian w.r.t. (abad, hip, knee):
// the hip joint sits at (0, side * abad_link, 0) from the abad joint, the
// knee at hip_link below it along the thigh; the knee angle does not move it.
void kneePositionAndJacobian(const config::LegGeometry& g, const kin::LegParams& lp, const JointTrig& trig, int leg,
                             Vec3& p_b, Mat3& J) {
  const double s0 = trig.s[3 * leg], c0 = trig.c[3 * leg];
  const double sh = trig.s[3 * leg + 1], ch = trig.c[3 * leg + 1];
  const double ux = g.hip_link * sh, uy = lp.side * g.abad_link, uz = -g.hip_link * ch;
  const Vec3 r(ux, c0 * uy - s0 * uz, s0 * uy + c0 * uz);  // Rx(q_abad) u
  p_b = lp.abad_location + r;
  const double dx = g.hip_link * ch, dz = g.hip_link * sh;  // d u / d q_hip = (dx, 0, dz)
  J << 0.0, dx, 0.0,            //
      -r.z(), -s0 * dz, 0.0,    //
      r.y(), c0 * dz, 0.0;
}

// Foot relative to the abad joint (body axes) and its Jacobian on the joint
// cos/sin the ABA also uses: one sincos per joint per physics step.
void footPositionAndJacobian(const kin::LegParams& p, const JointTrig& trig, int leg, Vec3& pos, Mat3& J) {
  dyn::footPositionAndJacobian(p, dyn::legTrig(trig.c, trig.s, leg), pos, J);
}

// Whole-robot mass, summed as config::kTotalMass is (so the nominal robot
// starts from exactly the same depth as before the plant took parameters).
double robotMass(const config::Robot& r) {
  return r.body.mass + kNumLegs * (r.abad.mass + r.hip.mass + r.knee.mass) + kNumJoints * r.rotor.mass;
}

// Solves H x = b for the symmetric positive definite mass matrix by an
// in-place Cholesky factorisation (plain loops: Eigen's blocked LDLT trips
// GCC's maybe-uninitialized warning under -march=native -Werror).
void solveSpd(dyn::MatV& H, dyn::VecV& b) {
  constexpr int n = dyn::kNv;
  for (int j = 0; j < n; ++j) {
    double d = H(j, j);
    for (int k = 0; k < j; ++k) d -= H(j, k) * H(j, k);
    const double ljj = std::sqrt(d);
    H(j, j) = ljj;
    for (int i = j + 1; i < n; ++i) {
      double s = H(i, j);
      for (int k = 0; k < j; ++k) s -= H(i, k) * H(j, k);
      H(i, j) = s / ljj;
    }
  }
  for (int i = 0; i < n; ++i) {  // L y = b
    double s = b[i];
    for (int k = 0; k < i; ++k) s -= H(i, k) * b[k];
    b[i] = s / H(i, i);
  }
  for (int i = n - 1; i >= 0; --i) {  // L^T x = y
    double s = b[i];
    for (int k = i + 1; k < n; ++k) s -= H(k, i) * b[k];
    b[i] = s / H(i, i);
  }
}

}  // namespace

RobotSimulator::RobotSimulator(const SimConfig& cfg, const config::Robot& robot)
    : cfg_(cfg),
      robot_(robot),
      model_(robot),
      imu_model_(cfg.imu),
      sensor_line_(cfg.sensor_delay_ticks),
      command_line_(cfg.command_delay_ticks) {
  law_ = config::SimContactParams{cfg_.normal_stiffness, cfg_.normal_damping, cfg_.tangential_stiffness,
                                  cfg_.tangential_damping, cfg_.mu};
  if (!(cfg_.physics_dt > 0.0)) cfg_.physics_dt = config::kSim.physics_dt;
  if (cfg_.actuator_substeps < 1) cfg_.actuator_substeps = 1;
  for (int leg = 0; leg < kNumLegs; ++leg) legs_[leg] = kin::legParams(leg);
  for (int j = 0; j < kNumJoints; ++j) {
    act_[j] = actuatorParamsForJoint(j, robot_);
    act_[j].dry_friction_velocity = cfg_.dry_friction_velocity;
    act_[j].voltage_limit = cfg_.voltage_limit;
    act_[j].kt_scale = cfg_.kt_scale[j];
    act_[j].damping *= cfg_.joint_friction_scale[j];
    act_[j].dry_friction *= cfg_.joint_friction_scale[j];
  }
  for (int j = 0; j < kNumJoints; ++j) {
    ActuatorLanes& al = act_lanes_[j / 4];
    const ActuatorParams& a = act_[j];
    const int l = j % 4;
    al.tau_max[l] = a.tau_max;
    al.gear_ratio[l] = a.gear_ratio;
    al.kt15[l] = 1.5 * a.motor_kt;
    al.resistance[l] = a.resistance;
    al.emf_per_qd[l] = 2.0 * a.motor_kt * a.kt_scale * a.gear_ratio;
    al.battery_voltage[l] = a.battery_voltage;
    al.motor_tau_max[l] = a.motor_tau_max;
    al.damping[l] = a.damping;
    al.dry_friction[l] = a.dry_friction;
    al.dry_friction_velocity[l] = a.dry_friction_velocity;
    al.kt_scale[l] = a.kt_scale;
  }
  // Corners of the trunk box: length 2 * abad x, width 2 * abad y, height 0.10
  // (Cheetah-Software's body box), centred on the body origin.
  const auto& a = robot_.leg.abad_location;
  const double hz = 0.05;
  int k = 0;
  for (double sx : {1.0, -1.0})
    for (double sy : {1.0, -1.0})
      for (double sz : {1.0, -1.0}) trunk_points_[k++] = Vec3(sx * a.x, sy * a.y, sz * hz);
  trunk_reach_ = trunk_points_[0].norm();
  knee_reach_ = robot_.leg.abad_link + robot_.leg.hip_link + cfg_.knee_radius;
  reset(dyn::RobotState{});
}

void RobotSimulator::reset(const dyn::RobotState& s) {
  state_ = s;
  state_.orientation.normalize();
  trig_ = jointTrig(state_.q);
  time_ = 0.0;
  diverged_ = !(state_.q.allFinite() && state_.qd.allFinite() && state_.position.allFinite() &&
                state_.v_body.allFinite() && state_.omega_body.allFinite() && state_.orientation.coeffs().allFinite());
  for (auto& c : foot_state_) c = ContactPointState{};
  for (auto& c : trunk_state_) c = ContactPointState{};
  for (auto& c : knee_state_) c = ContactPointState{};
  any_trunk_contact_ = false;
  report_ = ContactReport{};
  report_.min_friction_margin = std::numeric_limits<double>::infinity();
  tau_measured_.setZero();
  tau_applied_.setZero();
  accel_world_.setZero();
  imu_model_.reset();
  imu_ = imu_model_.sample(state_.orientation, state_.omega_body, accel_world_);
  command_line_.restart();
  restartSensorLine();
}

void RobotSimulator::resetStanding(double yaw) {
  dyn::RobotState s;
  s.orientation = Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()));
  for (int leg = 0; leg < kNumLegs; ++leg)
    for (int i = 0; i < kJointsPerLeg; ++i) s.q[3 * leg + i] = config::kStandJoint[i];
  double lowest = 0.0;
  for (int leg = 0; leg < kNumLegs; ++leg)
    lowest = std::fmin(lowest, kin::footInBody(leg, s.q.segment<3>(3 * leg)).z());
  // Start at the static depth of a quarter of the weight per foot, so the
  // settling below only has to take up the joints' sag.
  const double depth = cfg_.contacts_enabled
                           ? robotMass(robot_) * robot_.gravity / (4.0 * cfg_.normal_stiffness)
                           : 0.0;
  s.position = Vec3(0.0, 0.0, -lowest + robot_.leg.foot_radius - depth);
  reset(s);
  ActuatorCommand hold;
  for (int j = 0; j < kNumJoints; ++j) {
    hold.joint[j].q_ref = config::kStandJoint[j % kJointsPerLeg];
    hold.joint[j].kp = cfg_.stand_kp;
    hold.joint[j].kd = cfg_.stand_kd;
  }
  const int n = static_cast<int>(std::lround(cfg_.stand_settle_time / 1e-3));
  for (int i = 0; i < n; ++i) step(hold, 1e-3);
  time_ = 0.0;
  report_.body_contact_since_reset = report_.body_contact;
  imu_model_.reset();
  imu_ = imu_model_.sample(state_.orientation, state_.omega_body, accel_world_);
  restartSensorLine();
}

void RobotSimulator::step(const ActuatorCommand& cmd, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) return;
  report_.body_contact = false;
  const ActuatorCommand& acting = command_line_.push(cmd);
  if (!diverged_) {
    const int n = std::max(1, static_cast<int>(std::lround(dt / cfg_.physics_dt)));
    const double h = dt / n;
    for (int i = 0; i < n; ++i) physicsStep(acting, h);
    diverged_ = !(state_.qd.allFinite() && state_.v_body.allFinite() && state_.omega_body.allFinite() &&
                  state_.position.allFinite());
  }
  time_ += dt;
  report_.body_contact_since_reset = report_.body_contact_since_reset || report_.body_contact;
  imu_ = imu_model_.sample(state_.orientation, state_.omega_body, accel_world_);
  sensor_line_.push(sample());
}

void RobotSimulator::computeActuators(const ActuatorCommand& cmd, double h) {
  // The motor's PD runs far faster than the physics step: evaluate it at
  // actuator_substeps instants of the step along the joint's motion
  // q + qd t (the velocity is held inside one step) and apply the mean, so
  // saturation and the back-EMF limit act per sub-step.
  //
  // Four joints at a time (SIMD lanes) for the common case. The PD torque
  // is linear in the sub-step index and the pass-through set of the motor
  // is an interval: when the first and the last sub-step pass through
  // unchanged, all do, and the mean of the arithmetic sequence is the mean
  // of its ends (equal to rounding). Only a joint whose ends do not both
  // pass (saturation) runs its sub-steps through the scalar motor model.
  // The lane arithmetic is the scalar functions' (actuator_model.hpp),
  // operation for operation.
  using L = Eigen::Array<double, 4, 1>;
  const int ns = cfg_.actuator_substeps;
  const double dts = h / ns;
  const double t_last = (ns - 1) * dts;
  for (int b = 0; b < kNumJoints; b += 4) {
    const ActuatorLanes& al = act_lanes_[b / 4];
    L kp, kd, q_ref, qd_ref, tau_ff;
    for (int l = 0; l < 4; ++l) {
      const JointCommand& c = cmd.joint[b + l];
      kp[l] = c.kp, kd[l] = c.kd, q_ref[l] = c.q_ref, qd_ref[l] = c.qd_ref, tau_ff[l] = c.tau_ff;
    }
    // Any non-finite field makes this NaN (finite sums that overflow too,
    // which only costs the exact per-joint check below).
    if (!std::isfinite(((kp + kd + q_ref + qd_ref + tau_ff) * 0.0).sum())) {
      for (int l = 0; l < 4; ++l) {
        if (commandFinite(cmd.joint[b + l])) continue;
        kp[l] = kd[l] = q_ref[l] = qd_ref[l] = tau_ff[l] = 0.0;  // = JointCommand{}
      }
    }
    const L q = state_.q.segment<4>(b).array(), qd = state_.qd.segment<4>(b).array();
    const L damp = kd * (qd_ref - qd);
    const L t0 = kp * (q_ref - q) + damp + tau_ff;
    const L t1 = kp * (q_ref - (q + qd * t_last)) + damp + tau_ff;
    // motorPassesThrough of both ends (|x| <= m is x >= -m && x <= m, also for NaN).
    const L emf = al.emf_per_qd * qd;
    const L tm0 = t0 / al.gear_ratio, tm1 = t1 / al.gear_ratio;
    const L v0 = tm0 / al.kt15 * al.resistance + emf, v1 = tm1 / al.kt15 * al.resistance + emf;
    const bool vl = cfg_.voltage_limit;
    // With kp = 0 or qd = 0, t1 == t0 exactly and the mean below is t0, so
    // the scalar code's "all sub-steps equal" case needs no lane of its own.
    L tau = 0.5 * (t0 + t1);
    for (int l = 0; l < 4; ++l) {
      const bool p0 = std::fabs(t0[l]) <= al.tau_max[l] &&
                      (!vl || (std::fabs(v0[l]) <= al.battery_voltage[l] && std::fabs(tm0[l]) <= al.motor_tau_max[l]));
      const bool p1 = std::fabs(t1[l]) <= al.tau_max[l] &&
                      (!vl || (std::fabs(v1[l]) <= al.battery_voltage[l] && std::fabs(tm1[l]) <= al.motor_tau_max[l]));
      if (p0 && p1) continue;
      const int j = b + l;
      if (kp[l] == 0.0 || qd[l] == 0.0) {  // the sub-steps are all equal
        tau[l] = motorOutputTorque(act_[j], t0[l], qd[l]);
      } else {
        JointCommand c;
        c.kp = kp[l], c.kd = kd[l], c.q_ref = q_ref[l], c.qd_ref = qd_ref[l], c.tau_ff = tau_ff[l];
        double sum = 0.0;
        for (int k = 0; k < ns; ++k)
          sum += motorOutputTorque(act_[j], pdTorque(c, q[l] + qd[l] * (k * dts), qd[l]), qd[l]);
        tau[l] = sum / ns;
      }
    }
    tau_measured_.segment<4>(b) = tau.matrix();
    // jointFriction, lane-wise (tanh by tanhLanes, ~1 ulp of std::tanh).
    if (cfg_.joint_friction) {
      const L fr = -al.damping * qd - al.dry_friction * tanhLanes(qd / al.dry_friction_velocity);
      tau_applied_.segment<4>(b) = (al.kt_scale * tau).matrix() + fr.matrix();
    } else {
      tau_applied_.segment<4>(b) = (al.kt_scale * tau).matrix();
    }
  }
  if (cfg_.joint_stops) addJointStops();
}

void RobotSimulator::addJointStops() {
  const config::JointLimits& lim = robot_.limits;
  for (int j = 0; j < kNumJoints; ++j) {
    const int k = j % kJointsPerLeg;
    const double q = state_.q[j];
    double into = 0.0;  // signed depth into the stop
    if (q > lim.q_max[k]) into = q - lim.q_max[k];
    else if (q < lim.q_min[k]) into = q - lim.q_min[k];
    else continue;
    double t = -cfg_.stop_stiffness * into - cfg_.stop_damping * state_.qd[j];
    if (t * into > 0.0) t = 0.0;  // a stop pushes out, never holds the joint in
    tau_applied_[j] += t;         // not through the motor: tau_measured_ stays the motor's
  }
}

void RobotSimulator::addPointForce(const Vec3& p_b, const Vec3& f_world, const Mat3& R, int leg,
                                   const Mat3& J_leg, dyn::VecV& gen) const {
  const Vec3 f_b = R.transpose() * f_world;
  gen.segment<3>(0) += p_b.cross(f_b);
  gen.segment<3>(3) += f_b;
  if (leg >= 0) gen.segment<3>(6 + 3 * leg) += J_leg.transpose() * f_b;
}

void RobotSimulator::physicsStep(const ActuatorCommand& cmd, double h) {
  const Mat3 R = state_.orientation.toRotationMatrix();
  const Vec3& w = state_.omega_body;
  Vec3 foot_force[kNumLegs];
  dyn::VecV body_gen = dyn::VecV::Zero();
  bool body_forces = false;
  double margin = std::numeric_limits<double>::infinity();
  report_.body_force_world.setZero();
  report_.body_points_in_contact = 0;

  for (int leg = 0; leg < kNumLegs; ++leg) {
    foot_force[leg].setZero();
    report_.foot_in_contact[leg] = false;
    report_.foot_sliding[leg] = false;
  }
  const JointTrig& trig = trig_;
  Vec3 foot_moment[kNumLegs] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  bool any_moment = false;
  const double r = robot_.leg.foot_radius;  // the plant's own (a drawn robot's) foot
  if (cfg_.contacts_enabled) {
    for (int leg = 0; leg < kNumLegs; ++leg) {
      foot_moment[leg].setZero();
      const Vec3 qd3 = state_.qd.segment<3>(3 * leg);
      Vec3 p_leg;
      Mat3 J;
      footPositionAndJacobian(legs_[leg], trig, leg, p_leg, J);
      const Vec3 p_b = legs_[leg].abad_location + p_leg;
      const Vec3 v_b = state_.v_body + w.cross(p_b) + J * qd3;
      const Vec3 v_centre = R * v_b;
      ContactResult c;
      if (r > 0.0) {
        // The sphere touches at its lowest point d = (0, 0, -r) from the
        // centre; the shank's material point there moves with
        // v_centre + omega_shank x d, and the force acts there: on the
        // shank, the force at the centre plus the moment d x f.
        const Vec3 omega_shank = R * (w + kin::shankAngularJacobian(trig.c[3 * leg], trig.s[3 * leg]) * qd3);
        const Vec3 d(0.0, 0.0, -r);
        c = rollingSphereContact(law_, state_.position + R * p_b, v_centre, v_centre + omega_shank.cross(d), r, h,
                                 foot_state_[leg]);
        foot_moment[leg] = d.cross(c.force);
        any_moment = any_moment || c.in_contact;
      } else {
        c = groundContact(law_, state_.position + R * p_b, v_centre, 0.0, foot_state_[leg]);
      }
      foot_force[leg] = c.force;
      report_.foot_in_contact[leg] = c.in_contact;
      report_.foot_sliding[leg] = c.sliding;
      if (c.in_contact) margin = std::fmin(margin, c.friction_margin);
    }
    const Mat3 J0 = Mat3::Zero();
    // Cheap bounds first: no trunk corner is farther than trunk_reach_ from
    // the body origin, no knee farther than knee_reach_ from its abad joint.
    const bool trunk_may_touch = state_.position.z() <= trunk_reach_ || any_trunk_contact_;
    any_trunk_contact_ = false;
    for (int k = 0; trunk_may_touch && k < kNumTrunkPoints; ++k) {
      const Vec3& p_b = trunk_points_[k];
      const Vec3 p_w = state_.position + R * p_b;
      if (p_w.z() > 0.0 && !trunk_state_[k].in_contact) continue;  // the common case: far above
      const ContactResult c = groundContact(law_, p_w, R * (state_.v_body + w.cross(p_b)), 0.0, trunk_state_[k]);
      if (!c.in_contact) continue;
      any_trunk_contact_ = true;
      ++report_.body_points_in_contact;
      report_.body_force_world += c.force;
      if (cfg_.body_contact_forces) {
        addPointForce(p_b, c.force, R, -1, J0, body_gen);
        body_forces = true;
      }
    }
    if (cfg_.knee_contacts) {
      for (int leg = 0; leg < kNumLegs; ++leg) {
        if (!knee_state_[leg].in_contact &&
            state_.position.z() + R.row(2).dot(legs_[leg].abad_location) > knee_reach_)
          continue;
        const Vec3 qd3 = state_.qd.segment<3>(3 * leg);
        Vec3 p_b;
        Mat3 J;
        kneePositionAndJacobian(robot_.leg, legs_[leg], trig, leg, p_b, J);
        const Vec3 p_w = state_.position + R * p_b;
        if (p_w.z() > cfg_.knee_radius && !knee_state_[leg].in_contact) continue;
        const Vec3 v_w = R * (state_.v_body + w.cross(p_b) + J * qd3);
        const ContactResult c = groundContact(law_, p_w, v_w, cfg_.knee_radius, knee_state_[leg]);
        if (!c.in_contact) continue;
        ++report_.body_points_in_contact;
        report_.body_force_world += c.force;
        if (cfg_.body_contact_forces) {
          addPointForce(p_b, c.force, R, leg, J, body_gen);
          body_forces = true;
        }
      }
    }
  }
  for (int leg = 0; leg < kNumLegs; ++leg) report_.foot_force_world[leg] = foot_force[leg];
  report_.min_friction_margin = margin;
  if (report_.body_points_in_contact > 0) report_.body_contact = true;

  computeActuators(cmd, h);

  dyn::VecV vdot;
  const Vec3* moments = any_moment ? foot_moment : nullptr;
  if (aba_.usable())
    aba_.forwardDynamics(model_, state_, trig, tau_applied_, foot_force, vdot, moments);
  else
    forwardDynamicsPerLink(model_, state_, trig, tau_applied_, foot_force, vdot, moments);
  if (body_forces) {
    // ABA only takes foot forces; a fallen robot's trunk/knee forces go in
    // through the mass matrix (vdot is linear in the generalized force).
    // This costs a CRBA + 18x18 LDLT, but only while the body touches.
    dyn::MatV H;
    model_.massMatrix(state_, H);
    solveSpd(H, body_gen);
    vdot += body_gen;
  }
  // Classical acceleration of the body origin (the IMU) in the world frame.
  accel_world_ = R * (vdot.segment<3>(3) + w.cross(state_.v_body));
  integrate(state_, vdot, h);
  trig_ = jointTrig(state_.q);  // for the next physics step and footPositionsWorld()
}

void RobotSimulator::footPositionsWorld(Vec3 p[kNumLegs]) const {
  const Mat3 R = state_.orientation.toRotationMatrix();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    Vec3 p_leg;
    Mat3 J;
    footPositionAndJacobian(legs_[leg], trig_, leg, p_leg, J);
    p[leg] = state_.position + R * (legs_[leg].abad_location + p_leg);
  }
}

SensorData RobotSimulator::sample() const {
  SensorData d;
  d.time = time_;
  d.joints.q = state_.q;
  d.joints.qd = state_.qd;
  d.joints.tau = tau_measured_;
  d.imu = imu_;
  if (cfg_.quantize_joint_sensors) quantizer_.apply(d.joints);
  return d;
}

void RobotSimulator::restartSensorLine() {
  sensor_line_.restart();
  sensor_line_.push(sample());
}

}  // namespace omnileap::hil
