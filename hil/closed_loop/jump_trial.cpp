#include "hil/closed_loop/jump_trial.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "control/jump/torque_limit.hpp"
#include "hil/closed_loop/flight_phases.hpp"

namespace omnileap::hil {

namespace {
constexpr double kRad2Deg = 180.0 / M_PI;
double wrapAngle(double a) { return std::remainder(a, 2.0 * M_PI); }
Vec3 horizontal(const Vec3& v) { return Vec3(v.x(), v.y(), 0.0); }
bool anyFootDown(const ContactReport& c) {
  for (bool b : c.foot_in_contact)
    if (b) return true;
  return false;
}
}  // namespace

JumpResult runJumpTrial(ClosedLoop& loop, const jump::JumpCommand& cmd, const JumpTrialParams& p) {
  JumpResult r;
  r.command = cmd;
  r.t_command = loop.time();
  const dyn::RobotState start = loop.sim().truth();
  const Mat3 R0 = start.orientation.toRotationMatrix();
  const double yaw0 = rollPitchYaw(R0).z();
  const double z0 = start.position.z();
  Vec3 feet_start[kNumLegs];
  loop.sim().footPositionsWorld(feet_start);
  const Vec3 feet0 = feetCentre(feet_start);
  r.commanded = Vec3(cmd.distance_m * std::cos(yaw0 + cmd.direction_rad),
                     cmd.distance_m * std::sin(yaw0 + cmd.direction_rad), cmd.yaw_rad);
  r.accepted = loop.command(cmd);
  if (!r.accepted) return r;
  r.min_friction_margin = std::numeric_limits<double>::infinity();

  FlightPhases phases(p.liftoff_ticks);
  Vec3 v_est_air = Vec3::Zero(), v_true_air = Vec3::Zero(), v_sample_air = Vec3::Zero();
  // The truth's velocity at the last few tick starts, to find the one at the
  // time stamp of the sensor sample the estimate was built from.
  constexpr int kHistory = kMaxDelayTicks + 2;
  double hist_t[kHistory];
  Vec3 hist_v[kHistory];
  for (int i = 0; i < kHistory; ++i) {
    hist_t[i] = -1.0;
    hist_v[i].setZero();
  }
  int hist_head = 0;
  const auto& lim = config::kRobot.limits.tau_max;
  const int jumps_landed0 = loop.controller().status().jumps_landed;
  while (true) {
    const Vec12 q_begin = loop.sim().truth().q, qd_begin = loop.sim().truth().qd;
    hist_head = (hist_head + 1) % kHistory;
    hist_t[hist_head] = loop.sim().time();
    hist_v[hist_head] = loop.sim().truth().orientation.toRotationMatrix() * loop.sim().truth().v_body;
    loop.step();
    const double t = loop.time();
    const RobotSimulator& sim = loop.sim();
    const ContactReport& c = sim.contacts();
    const TickRecord& rec = loop.lastRecord();
    const jump::ControllerStatus& st = loop.controller().status();
    if (st.phase == jump::Phase::kPush && r.t_push == 0.0) r.t_push = t;
    const ActuatorCommand& cmd_sent = loop.lastCommand();
    for (int j = 0; j < kNumJoints; ++j) {
      const JointCommand& jc = cmd_sent.joint[j];
      const double tc = std::max(std::abs(jump::commandedTorque(jc, q_begin[j], qd_begin[j])),
                                 std::abs(jump::commandedTorque(jc, rec.q[j], rec.qd[j])));
      r.peak_abs_tau_cmd[j] = std::max(r.peak_abs_tau_cmd[j], tc);
      noteCommandedRatio(r, tc / lim[j % kJointsPerLeg], st.phase, t - r.t_command);
    }
    for (int j = 0; j < kNumJoints; ++j) {
      const double a = std::abs(rec.tau[j]), ff = std::abs(rec.tau_ff[j]);
      r.peak_abs_tau[j] = std::max(r.peak_abs_tau[j], a);
      r.peak_abs_tau_ff[j] = std::max(r.peak_abs_tau_ff[j], ff);
      const double ratio = a / lim[j % kJointsPerLeg];
      if (ratio > r.max_torque_ratio) {
        r.max_torque_ratio = ratio;
        r.torque_limit = lim[j % kJointsPerLeg];
      }
    }
    if (anyFootDown(c)) r.min_friction_margin = std::min(r.min_friction_margin, c.min_friction_margin);
    if (c.body_contact) r.body_contact = true;
    if (st.phase == jump::Phase::kSafe) r.went_safe = true;
    if (sim.diverged()) r.diverged = true;

    const FlightPhases::Stage stage = phases.update(t, anyFootDown(c));
    // The velocities at the first tick in the air: lift-off's, if the run lasts.
    if (phases.airRunStarted()) {
      v_est_air = rec.v_est;
      v_true_air = rec.v_true;
      v_sample_air = rec.v_true;
      const double t_sample = loop.controller().estimate().time;
      for (int i = 0; i < kHistory; ++i)
        if (std::abs(hist_t[i] - t_sample) < 0.5e-3) v_sample_air = hist_v[i];
    }
    if (stage == FlightPhases::Stage::kGround && phases.liftedOff()) {
      r.liftoff_v_est = v_est_air;
      r.liftoff_v_true = v_true_air;
      r.liftoff_v_true_at_sample = v_sample_air;
    }
    notePhasePositions(r, stage, phases, rec, start.position, feet0);
    r.lifted_off = phases.liftedOff();
    r.t_liftoff = phases.tLiftoff();
    r.touched_down = phases.touchedDown();
    r.t_touchdown = phases.tTouchdown();
    if (stage == FlightPhases::Stage::kFlight) {
      r.apex_abs_m = std::max(r.apex_abs_m, rec.p_true.z());
    } else if (stage == FlightPhases::Stage::kLanded) {
      r.max_abs_roll_deg = std::max(r.max_abs_roll_deg, std::abs(rec.rpy.x()) * kRad2Deg);
      r.max_abs_pitch_deg = std::max(r.max_abs_pitch_deg, std::abs(rec.rpy.y()) * kRad2Deg);
    }
    const bool settled = r.touched_down && t - r.t_touchdown >= p.settle_after_touchdown &&
                         (st.phase == jump::Phase::kStand || st.jumps_landed > jumps_landed0);
    if (settled || r.went_safe || r.diverged) break;
    if (t - r.t_command > p.timeout) {
      r.timed_out = true;
      break;
    }
  }
  const dyn::RobotState& s = loop.sim().truth();
  const Mat3 R = s.orientation.toRotationMatrix();
  const Vec3 rpy = rollPitchYaw(R);
  r.t_end = loop.time();
  r.achieved = Vec3(s.position.x() - start.position.x(), s.position.y() - start.position.y(),
                    wrapAngle(rpy.z() - yaw0));
  r.roll_landing_deg = rpy.x() * kRad2Deg;
  r.pitch_landing_deg = rpy.y() * kRad2Deg;
  r.end_speed = (R * s.v_body).norm();
  r.end_rate = s.omega_body.norm();
  r.pushoff_s = r.lifted_off ? r.t_liftoff - r.t_push : 0.0;
  r.flight_s = r.touched_down ? r.t_touchdown - r.t_liftoff : 0.0;
  r.apex_m = r.lifted_off ? r.apex_abs_m - z0 : 0.0;
  r.clamped = loop.controller().status().command_clamped;
  r.accel_clipped_samples = loop.controller().status().accel_clipped_samples;
  r.accel_over_max_run = loop.controller().status().accel_over_max_run;
  for (int j = 0; j < kNumJoints; ++j) {
    r.peak_abs_torque = std::max(r.peak_abs_torque, r.peak_abs_tau[j]);
    r.peak_commanded_torque = std::max(r.peak_commanded_torque, r.peak_abs_tau_cmd[j]);
  }
  if (!std::isfinite(r.min_friction_margin)) r.min_friction_margin = 0.0;
  r.success = jumpSucceeded(r, p);
  return r;
}

Vec3 feetCentre(const Vec3 (&feet)[kNumLegs]) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& f : feet) c += f;
  return c / double(kNumLegs);
}

void notePhasePositions(JumpResult& r, FlightPhases::Stage stage, const FlightPhases& phases, const TickRecord& rec,
                        const Vec3& body0, const Vec3& feet0) {
  if (stage == FlightPhases::Stage::kGround && phases.liftedOff())
    r.body_at_liftoff = horizontal(rec.p_true - body0);
  if (stage == FlightPhases::Stage::kFlight && phases.touchedDown()) {
    r.body_at_touchdown = horizontal(rec.p_true - body0);
    r.feet_at_touchdown = horizontal(feetCentre(rec.foot_world) - feet0);
  }
}

void noteCommandedRatio(JumpResult& r, double ratio, jump::Phase phase, double t_since_command) {
  if (!(ratio > r.max_commanded_ratio)) return;
  r.max_commanded_ratio = ratio;
  r.max_commanded_phase = phase;
  r.max_commanded_t = t_since_command;
}

bool jumpSucceeded(const JumpResult& r, const JumpTrialParams& p) {
  return r.touched_down && !r.went_safe && !r.diverged && !r.timed_out && !r.body_contact &&
         r.max_abs_roll_deg < p.max_tilt_deg && r.max_abs_pitch_deg < p.max_tilt_deg &&
         r.end_speed < p.still_speed && r.end_rate < p.still_rate;
}

}  // namespace omnileap::hil
