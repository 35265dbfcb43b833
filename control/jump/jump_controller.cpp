#include "control/jump/jump_controller.hpp"

#include <Eigen/LU>
#include <cmath>

#include "control/jump/torque_limit.hpp"
#include "control/kinematics/leg_kinematics.hpp"

namespace omnileap::jump {

namespace {

double yawOf(const Mat3& R) { return std::atan2(R(1, 0), R(0, 0)); }

Mat3 rotZ(double yaw) { return Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix(); }

// 1-D quintic from (0, 0, 0) at t = 0 to (p1, v1, 0) at t = T: the yaw profile
// of the push. Returns position and rate at t.
void yawProfile(double p1, double v1, double T, double t, double& p, double& v) {
  if (T <= 0.0) {
    p = p1;
    v = v1;
    return;
  }
  const double s = std::fmin(std::fmax(t / T, 0.0), 1.0);
  // Coefficients of p(s) = c3 s^3 + c4 s^4 + c5 s^5 with p(1) = p1,
  // p'(1) = v1 T, p''(1) = 0 (p, p', p'' zero at s = 0).
  const double w = v1 * T;
  const double c3 = 10.0 * p1 - 4.0 * w;
  const double c4 = -15.0 * p1 + 7.0 * w;
  const double c5 = 6.0 * p1 - 3.0 * w;
  p = ((c5 * s + c4) * s + c3) * s * s * s;
  v = ((5.0 * c5 * s + 4.0 * c4) * s + 3.0 * c3) * s * s / T;
}

}  // namespace

const char* toString(Phase p) {
  switch (p) {
    case Phase::kStand: return "STAND";
    case Phase::kPrepare: return "PREPARE";
    case Phase::kPush: return "PUSH";
    case Phase::kFlight: return "FLIGHT";
    case Phase::kLanding: return "LANDING";
    case Phase::kSafe: return "SAFE";
  }
  return "?";
}

JumpController::JumpController() {
  dampingCommand(last_stance_cmd_);
  landing_posture_.q = flight::standingPosture();
}

void JumpController::reset(const SensorData& s, double x, double y) {
  estimator_.reset(s, x, y);
  status_ = ControllerStatus{};
  has_pending_ = false;
  stance_latched_ = false;
  tick_count_ = 0;
  accel_over_run_ = 0;
  enter(Phase::kStand, s.time);
}

bool JumpController::command(const JumpCommand& cmd) {
  if (status_.phase != Phase::kStand || has_pending_) return false;
  const TakeoffTarget t = mapJumpCommand(cmd);
  if (!t.valid) return false;
  pending_ = cmd;
  has_pending_ = true;
  return true;
}

void JumpController::enter(Phase p, double t) {
  status_.phase = p;
  status_.phase_start = t;
  estimator_.setVelocityGain(p == Phase::kPush ? config::kEstimator.push_velocity_gain : config::kEstimator.velocity_gain);
  const bool stance = (p != Phase::kFlight);
  for (int i = 0; i < kNumLegs; ++i) status_.scheduled_contact[i] = stance;
  if (p == Phase::kLanding || p == Phase::kStand || p == Phase::kPrepare) stance_latched_ = false;
}

void JumpController::goSafe(SafeReason r, ActuatorCommand& out) {
  status_.phase = Phase::kSafe;
  status_.safe_reason = r;
  dampingCommand(out);
}

void JumpController::startPush(double t) {
  const est::EstimatedState& e = estimator_.state();
  status_.target = mapJumpCommand(pending_);
  status_.command_clamped = status_.target.clamped;
  // Calibration on the built-in model (README "Deviations"): in a sideways
  // push the far feet slide, the estimator's all-feet odometry reports the
  // body slower than it is, and the VMC overshoots the take-off speed; the
  // horizontal take-off state is requested smaller by 1 / (1 + k |u_y|).
  const double c = 1.0 / (1.0 + config::kJump.lateral_slip_compensation * std::abs(std::sin(pending_.direction_rad)));
  status_.target.dp.head<2>() *= c;
  status_.target.v.head<2>() *= c;
  has_pending_ = false;
  yaw0_ = yawOf(e.R);
  const Mat3 Rz = rotZ(yaw0_);
  plan::PlanRequest req;
  req.p0 = e.p;
  req.v0 = e.v;
  req.a0 = Vec3::Zero();
  req.p_end = e.p + Rz * status_.target.dp;
  req.v_end = Rz * status_.target.v;
  req.a_end = status_.target.a;
  if (plan::plan(req, config::kPlanner, traj_) != plan::PlanStatus::kOk) {
    // A finite hold trajectory was produced: stay on the ground.
    enter(Phase::kStand, t);
    return;
  }
  odometry_.reset(e.p, e.v, t);
  tilt_ref_.setZero();
  t_tilt_ = 0.0;
  status_.landing_goal = e.p + Rz * status_.target.landing;
  status_.landing_goal.z() = 0.0;
  status_.jumps_started++;
  status_.t_push = t;
  enter(Phase::kPush, t);
}

void JumpController::stanceControl(const SensorData& s, ActuatorCommand& out, bool run_wbc) {
  const est::EstimatedState& e = estimator_.state();
  if (!run_wbc) {
    out = last_stance_cmd_;
    return;
  }
  // Body reference: over the feet in contact, roll = pitch = 0, yaw held.
  int n = 0;
  Vec3 centre = Vec3::Zero();
  for (int i = 0; i < kNumLegs; ++i)
    if (e.contact[i]) {
      centre += e.foot_world[i];
      ++n;
    }
  if (!stance_latched_) {
    stance_yaw_ = yawOf(e.R);
    stance_xy_ = e.p;
    if (n >= 3) stance_latched_ = true;
  }
  Vec3 p_ref = stance_xy_;
  if (n >= 3) p_ref.head<2>() = (centre / n).head<2>();
  // stand_height is the body above the foot points (sphere centres), which
  // sit the foot radius above the ground.
  p_ref.z() = config::kJump.stand_height + config::kRobot.leg.foot_radius;
  // Joint posture consistent with that reference: feet where they are in the
  // world, expressed in the reference body frame.
  const Mat3 R_ref = rotZ(stance_yaw_);
  Vec12 q_post = flight::standingPosture();
  for (int i = 0; i < kNumLegs; ++i) {
    if (!e.contact[i]) {
      q_post.segment<3>(3 * i) = landing_posture_.q.segment<3>(3 * i);
      continue;
    }
    const Vec3 foot_b = R_ref.transpose() * (e.foot_world[i] - p_ref);
    Vec3 q;
    if (kin::inverseKinematics(i, foot_b, q) == kin::IkStatus::kOk) q_post.segment<3>(3 * i) = q;
  }
  wbc::WbcInput in;
  in.state.orientation = e.orientation;
  in.state.position = e.p;
  in.state.omega_body = e.omega_body;
  in.state.v_body = e.R.transpose() * e.v;
  in.state.q = s.joints.q;
  in.state.qd = s.joints.qd;
  for (int i = 0; i < kNumLegs; ++i) in.contact[i] = e.contact[i];
  in.ref.p = p_ref;
  in.ref.v = Vec3::Zero();
  in.ref.yaw = stance_yaw_;
  in.ref.q_posture = q_post;
  wbc::WbcOutput w;
  status_.wbc_status = wbc_.compute(in, w);
  if (status_.wbc_status == wbc::WbcStatus::kQpFallback) status_.qp_failures++;
  out = w.cmd;
  status_.f_world = w.f_world;
  status_.p_ref = p_ref;
  status_.v_ref.setZero();
  last_stance_cmd_ = out;
}

void JumpController::pushControl(const SensorData& s, ActuatorCommand& out, double t) {
  const est::EstimatedState& e = estimator_.state();
  plan::TrajectorySample ref;
  plan::evaluate(traj_, t, ref);
  double yaw = 0.0, yaw_rate = 0.0;
  yawProfile(status_.target.push_yaw, status_.target.takeoff_yaw_rate, traj_.times.T[3], t, yaw, yaw_rate);
  vmc::VmcInput in;
  in.body.R = e.R;
  in.body.p = e.p;
  in.body.v = e.v;
  in.body.omega_body = e.omega_body;
  in.ref.p = ref.p;
  in.ref.v = ref.v;
  in.ref.a = ref.a;
  in.ref.R = rotZ(yaw0_ + yaw);
  in.ref.omega_body = in.ref.R.transpose() * Vec3(0.0, 0.0, yaw_rate);
  const double km = config::kJump.push_momentum_gain;
  if (km != 0.0) {
    // Zero roll/pitch angular momentum of the whole robot: the body turns
    // against what the legs carry (first three rows of the mass matrix:
    // angular momentum about the body origin, body axes).
    dyn::RobotState rs;
    rs.orientation = e.orientation;
    rs.position = e.p;
    rs.omega_body = e.omega_body;
    rs.v_body = e.R.transpose() * e.v;
    rs.q = s.joints.q;
    rs.qd = s.joints.qd;
    model_.massMatrix(rs, H_);
    const Vec3 l_legs = H_.block<3, kNumJoints>(0, 6) * s.joints.qd;
    const Mat3 Ic = H_.block<3, 3>(0, 0);
    const Vec3 w_comp = -(Ic.inverse() * l_legs);
    if (w_comp.allFinite()) {
      const Vec3 w_ref = km * Vec3(config::kJump.push_momentum_roll_scale * w_comp.x(), w_comp.y(), 0.0);
      in.ref.omega_body.head<2>() += w_ref.head<2>();
      // The attitude reference turns with that rate: with R_ref held level,
      // the attitude PD pulls the body back within a few ms and cancels the
      // rate feed-forward, so the body left with the legs' momentum still
      // uncompensated (with Table I's gains it pitched ~0.7 rad/s nose-up
      // through every flight). Roll is scaled separately
      // (kJump.push_momentum_roll_scale, jump_params.hpp).
      const double dt = t - t_tilt_;
      if (dt > 0.0 && dt < 0.01) tilt_ref_.head<2>() += w_ref.head<2>() * dt;
    }
    t_tilt_ = t;
    const double a = tilt_ref_.norm();
    if (a > 0.0 && std::isfinite(a)) in.ref.R = in.ref.R * Eigen::AngleAxisd(a, tilt_ref_ / a).toRotationMatrix();
  }
  in.q = s.joints.q;
  in.qd = s.joints.qd;
  for (int i = 0; i < kNumLegs; ++i) in.contact[i] = true;
  vmc::VmcOutput v;
  status_.vmc_status = vmc_.compute(in, v);
  if (status_.vmc_status == vmc::VmcStatus::kQpFallback) status_.qp_failures++;
  for (int j = 0; j < kNumJoints; ++j) {
    JointCommand& c = out.joint[j];
    c.q_ref = s.joints.q[j];
    c.qd_ref = 0.0;
    c.kp = 0.0;
    c.kd = 0.0;
    c.tau_ff = v.tau[j];
  }
  status_.f_world = v.f_world;
  status_.p_ref = ref.p;
  status_.v_ref = ref.v;
}

bool JumpController::estimateStage(const SensorData& s) {
  ++tick_count_;
  if (status_.phase == Phase::kSafe) return false;
  // A reading beyond the accelerometer's range is its saturation: a fault
  // only when it stays there (config::kImuLimits.accel_over_samples); a
  // touchdown impact on stiff ground is a sample or two. Until then the
  // estimator gets the clipped reading, and the rest of the sample is
  // checked as usual.
  const double a_max = config::kImuLimits.max_accel;
  const bool accel_over = s.imu.accel.allFinite() && s.imu.accel.cwiseAbs().maxCoeff() > a_max;
  accel_over_run_ = accel_over ? accel_over_run_ + 1 : 0;
  const SensorData* used = &s;
  SensorData clipped;
  if (accel_over) {
    status_.accel_clipped_samples++;
    status_.accel_over_max_run = std::max(status_.accel_over_max_run, accel_over_run_);
    if (accel_over_run_ < config::kImuLimits.accel_over_samples) {
      clipped = s;
      clipped.imu.accel = clipped.imu.accel.cwiseMax(-a_max).cwiseMin(a_max);
      used = &clipped;
    }
  }
  const SafeReason bad = checkSensors(*used);
  if (bad != SafeReason::kNone) {
    status_.phase = Phase::kSafe;
    status_.safe_reason = bad;
    return false;
  }
  estimator_.update(*used, status_.scheduled_contact);
  if (status_.phase == Phase::kPush || status_.phase == Phase::kFlight)
    odometry_.update(estimator_.state(), *used, status_.phase == Phase::kPush, odometryParams());
  return true;
}

void JumpController::planStage(const SensorData& s) {
  if (status_.phase == Phase::kSafe) return;
  const double t = s.time;
  const double tp = t - status_.phase_start;
  const auto& J = config::kJump;
  // Phase transitions (time-scheduled); the plan is solved at PUSH entry.
  switch (status_.phase) {
    case Phase::kStand:
      if (has_pending_) enter(Phase::kPrepare, t);
      break;
    case Phase::kPrepare:
      if (tp >= J.prepare_duration) startPush(t);
      break;
    case Phase::kPush:
      if (tp >= traj_.times.T[3]) {
        status_.t_flight = t;
        enter(Phase::kFlight, t);
        updateLandingPosture();
      }
      break;
    case Phase::kFlight:
      if (tp >= J.landing_early * status_.target.flight_time) {
        status_.t_landing = t;
        enter(Phase::kLanding, t);
      }
      break;
    case Phase::kLanding:
      if (tp >= J.landing_duration) {
        status_.jumps_landed++;
        status_.t_stand = t;
        enter(Phase::kStand, t);
      }
      break;
    case Phase::kSafe:
      break;
  }
}

void JumpController::controlStage(const SensorData& s, ActuatorCommand& out) {
  const double t = s.time;
  const long wbc_every = config::kJump.wbc_period_ticks;
  const bool phase_changed = (status_.phase_start == t);
  switch (status_.phase) {
    case Phase::kStand:
    case Phase::kPrepare:
    case Phase::kLanding:
      stanceControl(s, out, phase_changed || tick_count_ % wbc_every == 0);
      break;
    case Phase::kPush:
      pushControl(s, out, t - status_.phase_start);
      break;
    case Phase::kFlight:
      if (!phase_changed) updateLandingPosture();
      flight::flightCommand(landing_posture_, out);
      status_.f_world.setZero();
      break;
    case Phase::kSafe:
      dampingCommand(out);
      return;
  }
  if (!clampCommand(out)) {
    goSafe(SafeReason::kBadOutput, out);
    return;
  }
  // LANDING starts before the planned touchdown (kJump.landing_early); the
  // impact window runs from there to impact_window_s after it.
  const bool impact = status_.phase == Phase::kLanding &&
                      t - status_.t_flight < status_.target.flight_time + config::kJump.impact_window_s;
  const double margin = impact ? config::kJump.impact_torque_margin : config::kJump.torque_margin;
  status_.torque_limited += limitCommandedTorque(out, s.joints.q, s.joints.qd, margin, config::kJump.torque_latency_s);
}

PushOdometryParams JumpController::odometryParams() const {
  const auto& J = config::kJump;
  return PushOdometryParams{J.odometry_load_share, J.odometry_friction_ratio, J.odometry_velocity_gain};
}

// Where the feet go in flight. The body keeps moving ballistically until the
// feet touch at landing_height; after touchdown the stance controller
// re-centres it over the feet, so the robot comes to rest over the feet's
// centre = touchdown point + placement shift. The shift is the Raibert
// placement (which the take-off mapping already counted in the jump) plus a
// bounded correction that moves that rest point onto the commanded landing
// point when the take-off state was off.
void JumpController::updateLandingPosture() {
  const est::EstimatedState& e = estimator_.state();
  const auto& F = config::kFlight;
  const double g = config::kRobot.gravity;
  const Vec3& p = odometry_.p();
  const Vec3& v = odometry_.v();
  // The feet touch when the body is landing_height above the foot centres,
  // i.e. landing_height + foot radius above the ground.
  const double drop = std::fmax(p.z() - F.landing_height - config::kRobot.leg.foot_radius, 0.0);
  const double t_rem = (v.z() + std::sqrt(v.z() * v.z() + 2.0 * g * drop)) / g;
  Vec3 td = p + v * t_rem;
  td.z() = 0.0;
  const Vec3 raibert = flight::raibertShift(Vec3(v.x(), v.y(), 0.0));
  Vec3 corr = status_.landing_goal - (td + raibert);
  corr.z() = 0.0;
  const double n = corr.norm();
  if (n > F.landing_correction_max) corr *= F.landing_correction_max / n;
  if (!corr.allFinite()) corr.setZero();
  status_.touchdown_predicted = td;
  landing_posture_ = flight::levelLandingPosture(e.R, yawOf(e.R), raibert + corr);
}

void JumpController::tick(const SensorData& s, ActuatorCommand& out) {
  if (estimateStage(s)) planStage(s);
  controlStage(s, out);
}

}  // namespace omnileap::jump
