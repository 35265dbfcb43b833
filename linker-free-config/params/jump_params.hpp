// Parameters of the jump phase machine (control/jump/): phase durations, the
// mapping of a jump command into Table I's take-off box, and the bad-input
// thresholds (the IMU's are config::kImuLimits, can_params.hpp). Types and Mini Cheetah defaults, namespace omnileap::config.
#pragma once

#include "linker-free-config/params/can_params.hpp"
#include "linker-free-config/params/config_types.hpp"

namespace omnileap::config {

struct JumpParams {
  double prepare_duration;    // s, settle on four feet before the push
  double landing_duration;    // s, WBC landing before STAND
  double takeoff_vz;          // m/s, default vertical take-off speed (Table I: 1.5..3.5)
  double takeoff_az;          // m/s^2, vertical acceleration at take-off (Table I: 10..40)
  double takeoff_dz;          // m, vertical displacement of the push (Table I: +-0.05)
  double landing_early;       // fraction of the predicted flight time after which LANDING starts
  double max_push_yaw;        // rad, yaw turned during the push
  double max_takeoff_yaw_rate;// rad/s, yaw rate at take-off (carried through the flight)
  double stand_height;        // m, body origin above the foot points (sphere centres) in STAND
  int wbc_period_ticks;       // WBC runs every N controller ticks (500 Hz at 1 kHz)
  // Bad input: beyond these the controller goes SAFE (and beyond
  // config::kImuLimits, shared with the firmware supervisor).
  double joint_limit_margin;  // rad beyond the configured joint range
  double max_tilt;            // rad, roll or pitch beyond which the robot is unsafe
  // The damping command of the SAFE state.
  double safe_kd;             // N m s / rad
  // Push/flight odometry on the loaded feet (control/jump/push_odometry.hpp).
  double odometry_load_share;     // a foot is used with >= this share of the total vertical force
  double odometry_friction_ratio; // ... and |f_t| / f_z below this (a sliding foot sits on the cone)
  double odometry_velocity_gain;  // per-tick blend towards the loaded feet's velocity
  // Commanded torque kp (q_ref - q) + kd (qd_ref - qd) + tau_ff is kept
  // within this fraction of the joint torque limit (the motor board
  // re-evaluates the PD between ticks, so the margin absorbs that drift).
  double torque_margin;
  // The same fraction for the first impact_window_s of LANDING: at
  // touchdown the joint rates jump within a tick (knee ~10 rad/s), after
  // the sample the command was limited on, and the motor board's kd term
  // grows with them; the smaller margin leaves room for it.
  double impact_torque_margin;
  double impact_window_s;
  // The motor board evaluates that law on the joint state it has when the
  // command arrives, later than the sample the command was computed from:
  // the tick itself (1 ms) plus the sensor and command latency (up to 2 ms
  // in the randomised plants, hil/sim/README.md). The limit holds at the
  // measured state and at the state predicted this long ahead along the
  // measured joint rate (q + qd t); the PD is linear in q, so it holds at
  // every state in between.
  double torque_latency_s;
  // Calibration (fitted on the built-in model, see control/jump/README.md):
  // the horizontal take-off state of a jump in direction u is scaled by
  // 1 / (1 + k |u_y|), because the sliding far feet of a sideways push make
  // the VMC (tracking the estimator) overshoot the take-off speed.
  double lateral_slip_compensation;
  // PUSH: the body's roll/pitch rate reference is shifted by
  // -gain * I_c^-1 L_legs (L_legs the legs' angular momentum relative to the
  // body, I_c the composite rotational inertia, both from the mass matrix)
  // so that the whole robot leaves with no roll/pitch angular momentum: in
  // flight the PD stops the legs and the body would otherwise inherit theirs
  // (the pitch that grows through the flight). 0 = the paper's body-rate law.
  double push_momentum_gain;
  // The roll row's share of that gain relative to pitch. With the stiffer
  // attitude PD (kVmcExtra.attitude_kp_w / kd_w) the body follows the
  // compensation closely; in a sideways push the legs swing back in flight
  // and the body, left level in roll at 1.0, landed rolled 12.7 deg. 1.15 is
  // the measured choice: 1.0 and 1.3 gave 99.2 % and 92.2 % success on
  // randomised robots (seed 1), 1.15 gave 99.0 % with 9.9 deg sideways roll.
  double push_momentum_roll_scale;
};

constexpr JumpParams makeJump() {
  JumpParams p{};
  p.prepare_duration = 0.15;
  p.landing_duration = 0.60;
  p.takeoff_vz = 1.6;
  p.takeoff_az = 10.0;
  p.takeoff_dz = 0.05;
  p.landing_early = 0.80;
  p.max_push_yaw = 0.15;
  p.max_takeoff_yaw_rate = 1.5;
  p.stand_height = 0.27;
  p.wbc_period_ticks = 2;  // WBC at 500 Hz
  p.joint_limit_margin = 0.3;
  p.max_tilt = 1.0;  // 57 deg
  p.safe_kd = 1.0;
  p.odometry_load_share = 0.15;
  p.odometry_friction_ratio = 0.4;  // mu 0.5 of Table I, with margin
  // Like the estimator's push blend (kEstimator.push_velocity_gain): the
  // accelerometer carries the push. Leg odometry of a rolling foot depends
  // on the foot radius (its centre moves r per radian of shank rotation),
  // which the controller cannot know on an unknown robot: at 0.2 the
  // landing point moved ~1.9 cm per cm of radius mismatch (3.6 cm median
  // error on point feet against the configured 2 cm spheres).
  p.odometry_velocity_gain = 0.001;
  p.torque_margin = 0.95;
  p.impact_torque_margin = 0.75;
  p.impact_window_s = 0.05;
  p.torque_latency_s = 0.003;
  p.lateral_slip_compensation = 0.45;  // fitted at 0.15 m left and front-left
  p.push_momentum_gain = 1.0;
  p.push_momentum_roll_scale = 1.15;
  return p;
}
inline constexpr JumpParams kJump = makeJump();

}  // namespace omnileap::config
