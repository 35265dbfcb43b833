// One scored jump on the built-in model: command it from STAND, run until the
// robot has stood for settle_after_touchdown seconds after touchdown (or a
// timeout), and measure what happened from the model's truth.
//
// Lift-off and touchdown are taken from the model's foot contacts, made robust
// against chatter during the fast leg extension: lift-off is the first tick
// of a run of >= liftoff_ticks ticks with no foot in contact; touchdown the
// first tick after lift-off with any foot in contact.
//
// success = the robot landed on its feet (a touchdown happened, the model did
// not diverge, the controller did not go SAFE), |roll| and |pitch| stayed
// under 15 deg from touchdown to the end, nothing but the feet touched the
// ground, and 1 s after touchdown it stood still (|v| < 0.05 m/s,
// |omega| < 0.2 rad/s).
//
// achieved = the body origin's horizontal displacement (world frame) at rest,
// settle_after_touchdown after touchdown, relative to its position when the
// command was given; the yaw change likewise.
#pragma once

#include "hil/closed_loop/closed_loop.hpp"
#include "hil/closed_loop/flight_phases.hpp"

namespace omnileap::hil {

struct JumpTrialParams {
  double settle_after_touchdown = 1.0;  // s
  double timeout = 4.0;                 // s after the command
  int liftoff_ticks = 5;
  double max_tilt_deg = 15.0;
  double still_speed = 0.05;            // m/s
  double still_rate = 0.2;              // rad/s
};

struct JumpResult {
  jump::JumpCommand command;
  bool accepted = false;
  bool clamped = false;
  Vec3 commanded = Vec3::Zero();   // x, y (world, from the start), yaw (rad)
  Vec3 achieved = Vec3::Zero();    // same, measured at touchdown + settle
  double t_command = 0.0, t_push = 0.0, t_liftoff = 0.0, t_touchdown = 0.0, t_end = 0.0;
  double pushoff_s = 0.0;          // push start -> lift-off
  double flight_s = 0.0;           // lift-off -> touchdown
  // Body origin velocity (world) at the lift-off tick: the controller's
  // estimate (what the push was closed on) and the model's truth at the end
  // of that tick. The estimate is built from a sensor sample stamped earlier
  // (the tick's start, and earlier again by the sensor latency), so
  // liftoff_v_true_at_sample is the truth at that sample's time stamp: the
  // estimator's own error is |v_est - v_true_at_sample|, and
  // |v_true_at_sample - v_true| is what the body's acceleration changes the
  // velocity by over the latency.
  Vec3 liftoff_v_est = Vec3::Zero(), liftoff_v_true = Vec3::Zero(), liftoff_v_true_at_sample = Vec3::Zero();
  // Where the displacement arises (world, horizontal x, y, relative to the
  // start like achieved): the body origin at lift-off and at touchdown, and
  // the centre of the four feet at touchdown relative to their centre at the
  // start (what foot placement in flight aims at the commanded point).
  Vec3 body_at_liftoff = Vec3::Zero(), body_at_touchdown = Vec3::Zero();
  Vec3 feet_at_touchdown = Vec3::Zero();
  double apex_m = 0.0;             // highest body origin above its start height during the flight
  double apex_abs_m = 0.0;         // highest body origin above the ground
  double peak_abs_tau[kNumJoints] = {};  // applied joint torque, N m
  double peak_abs_tau_ff[kNumJoints] = {};  // commanded feed-forward, N m
  // Commanded torque kp (q_ref - q) + kd (qd_ref - qd) + tau_ff, what the
  // motor board executes (before its saturation), evaluated with the model's
  // joint state at the start and at the end of each 1 ms tick.
  double peak_abs_tau_cmd[kNumJoints] = {};
  double peak_commanded_torque = 0.0;  // max over joints
  double max_commanded_ratio = 0.0;    // max over joints and time of |tau_cmd| / limit
  jump::Phase max_commanded_phase = jump::Phase::kStand;  // the controller's phase at that maximum
  double max_commanded_t = 0.0;        // s after the command
  double peak_abs_torque = 0.0;    // max over joints
  double torque_limit = 0.0;       // limit of the joint with the largest |tau| / limit
  double max_torque_ratio = 0.0;   // max over joints and time of |tau| / limit
  double min_friction_margin = 0.0;  // N, min over the jump of (mu fn - |ft|) of the feet in contact
  bool body_contact = false;
  double roll_landing_deg = 0.0, pitch_landing_deg = 0.0;   // at the end
  double max_abs_roll_deg = 0.0, max_abs_pitch_deg = 0.0;   // touchdown -> end
  double end_speed = 0.0, end_rate = 0.0;
  // Accelerometer samples beyond kImuLimits.max_accel during the jump, and
  // the longest run of consecutive ones (the controller's counts).
  int accel_clipped_samples = 0, accel_over_max_run = 0;
  bool lifted_off = false, touched_down = false, went_safe = false, diverged = false, timed_out = false;
  bool success = false;
};

JumpResult runJumpTrial(ClosedLoop& loop, const jump::JumpCommand& cmd, const JumpTrialParams& p = JumpTrialParams{});

// Measurements every scorer takes the same way, one tick at a time (the
// built-in model here, MuJoCo in tools/omnileap-mujoco/mujoco_rig.cpp):
//  - where the displacement arises: the body origin at the lift-off tick and
//    at the touchdown tick, and the feet's centre at touchdown, relative to
//    body0 / feet0 at the command (stage: what FlightPhases::update returned);
//  - the largest commanded-torque ratio, with the controller's phase and the
//    time after the command at which it occurred.
Vec3 feetCentre(const Vec3 (&feet)[kNumLegs]);
void notePhasePositions(JumpResult& r, FlightPhases::Stage stage, const FlightPhases& phases, const TickRecord& rec,
                        const Vec3& body0, const Vec3& feet0);
void noteCommandedRatio(JumpResult& r, double ratio, jump::Phase phase, double t_since_command);

// The success criteria above, on a result whose measurements are filled in
// (also by the scoring of other plants, e.g. tools/omnileap-mujoco).
bool jumpSucceeded(const JumpResult& r, const JumpTrialParams& p = JumpTrialParams{});

}  // namespace omnileap::hil
