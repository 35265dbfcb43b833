// Parameters of the state estimator (control/estimator/). Types and Mini
// Cheetah defaults, namespace omnileap::config.
#pragma once

#include "linker-free-config/params/config_types.hpp"

namespace omnileap::config {

struct EstimatorParams {
  double velocity_gain;     // per tick blend of leg-odometry velocity into the IMU prediction (0..1)
  // The same blend during PUSH (the jump controller switches to it). The
  // push starts from rest and lasts ~0.35 s, so the accelerometer integrated
  // from there is good to a few mm/s (IMU noise sigma 0.05 m/s^2 ->
  // 0.05 * 1e-3 * sqrt(350) ~ 1 mm/s), while the leg odometry is off by
  // (foot-radius error) x (shank rate): a plant whose feet are 2 cm smaller
  // than the controller's reads ~0.1 m/s low at lift-off. 0.005 per tick (a
  // 0.2 s time constant, the steady-state gain of a scalar Kalman filter
  // with accel-driven process noise against ~1 cm/s of odometry noise) lets
  // the accelerometer carry the push and the odometry only remove its drift.
  // The odometry's error in the push is a bias, not white noise: it grows
  // with the shank rate (rolling of a foot whose radius differs from the
  // assumed one, ground compliance), largest at lift-off and of the same
  // sign in every jump, so the gain is set below that white-noise figure:
  // 0.001 (a 1 s time constant). Randomised sweeps, both seeds (README):
  // lift-off error against the truth at the sample's time stamp, median /
  // p99, 0.020 / 0.061-0.067 m/s at 0.005, 0.013 / 0.032 at 0.002,
  // 0.011 / 0.021 at 0.001, 0.010 / 0.015 at 0 (no drift correction left).
  double push_velocity_gain;
  double position_gain;     // per tick blend of leg-odometry position (0..1)
  double touchdown_force;   // N, estimated vertical foot force that marks a foot as down
  double nominal_dt;        // s, used when the time stamps are unusable
};

constexpr EstimatorParams makeEstimator() {
  EstimatorParams p{};
  p.velocity_gain = 0.2;
  p.push_velocity_gain = 0.001;
  p.position_gain = 0.05;
  p.touchdown_force = 20.0;
  p.nominal_dt = 0.001;
  return p;
}
inline constexpr EstimatorParams kEstimator = makeEstimator();


// Linear Kalman filter estimator (control/estimator/kalman_estimator.hpp).
// Standard deviations; the filter squares them. Why each default:
struct KalmanEstimatorParams {
  // Process: the IMU's acceleration error per 1 ms sample. A VN-100 class
  // IMU has ~1.4e-3 m/s^2/sqrt(Hz) white noise (0.045 m/s^2 per sample at
  // 1 kHz), but on a jumping robot the trunk vibrates and the accelerometer
  // is not exactly at the body origin (omega x (omega x r), alpha x r with
  // r ~ 5 cm: ~0.5 m/s^2 during a push), so the model error dominates:
  // 0.5 m/s^2. (On the built-in model, whose IMU is perfect, 0.5 vs 1.0
  // halves the PUSH velocity error of a turning jump; see the README.)
  double accel_std;
  // Extra random walk of the body position per tick (m): integration and
  // timing error not covered by accel_std.
  double position_process_std;
  // Random walk of a stance foot per tick (m): rubber foot rolling and
  // slipping. 0.1 mm per ms (0.1 m/s of slip at 1 sigma) lets a slipping
  // foot move rather than drag the body estimate along.
  double foot_process_std;
  // Measurement: stance foot position relative to the body from the leg
  // kinematics (m): link lengths, encoder offsets, foot radius.
  double foot_position_std;
  // Measurement: body velocity implied by one stance foot, -R (J qd + omega
  // x r) (m/s): encoder velocity noise through J (~0.2 m/rad), foot rolling
  // and ground compliance during impacts.
  double foot_velocity_std;
  // Measurement: stance foot height = 0 (m): flat ground, foot compression.
  double foot_height_std;
  // After a foot is confirmed down its measurement variances start
  // suspect_variance_factor times larger and fall linearly to nominal over
  // trust_ramp_s (the first ms after touchdown the foot still bounces).
  double trust_ramp_s;
  double suspect_variance_factor;
  // Slip gate: a stance foot whose velocity innovation has a Mahalanobis
  // distance above slip_gate (against the IMU prediction) is taken as
  // slipping and skipped for the tick; 0 turns the gate off. 3 rejects ~3 %
  // of good 3-dof innovations (chi-square) and catches a foot sliding at a
  // few tenths of a m/s, which the model shows in a turning push.
  double slip_gate;
  // Down-weighting of a foot likely to slide: below low_load_share of the
  // total vertical foot force its variances grow smoothly up to
  // low_load_variance_factor at zero load; a foot whose estimated force has
  // |f_t| > cone_ratio f_z gets the factor too (0 turns either off). The
  // far feet of a sideways or diagonal push carry a few N at the end of the
  // push and slide (control/jump/README.md).
  double low_load_share;
  double low_load_variance_factor;
  double cone_ratio;
  // Initial uncertainty at reset(): body position (m), velocity (m/s).
  double initial_position_std;
  double initial_velocity_std;
};

constexpr KalmanEstimatorParams makeKalmanEstimator() {
  KalmanEstimatorParams p{};
  p.accel_std = 0.5;
  p.position_process_std = 1.0e-5;
  p.foot_process_std = 1.0e-4;
  p.foot_position_std = 2.0e-3;
  p.foot_velocity_std = 0.1;
  p.foot_height_std = 2.0e-3;
  p.trust_ramp_s = 0.01;
  p.suspect_variance_factor = 100.0;
  p.slip_gate = 3.0;
  p.low_load_share = 0.1;
  p.low_load_variance_factor = 100.0;
  p.cone_ratio = 0.6;
  p.initial_position_std = 0.01;
  p.initial_velocity_std = 0.1;
  return p;
}
inline constexpr KalmanEstimatorParams kKalmanEstimator = makeKalmanEstimator();

}  // namespace omnileap::config
