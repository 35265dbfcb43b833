// Parameters of the firmware safety supervisor (firmware/safety/) and the
// start-up sequence (firmware/startup/): types and Mini Cheetah defaults,
// namespace omnileap::config. Owned by those modules; see module_params.hpp.
// All times are in firmware ticks (1 tick = 1 ms at the 1 kHz loop).
#pragma once

#include "common/config_types.hpp"

namespace omnileap::config {

struct SafetyParams {
  // Watchdogs. A fault is declared on the first tick whose age exceeds the
  // threshold, i.e. at most threshold + 1 ticks after the last good frame.
  int motor_reply_timeout_ticks;  // a motor without a reply for longer -> SAFE
  int imu_timeout_ticks;          // no new IMU sample for longer -> SAFE
  // IMU plausibility (a decoded sample beyond these -> SAFE at once).
  double imu_max_quat_norm_error; // | |q| - 1 |
  double imu_max_gyro;            // rad/s, any axis
  double imu_max_accel;           // m/s^2, any axis (the sensor range is 16 g)
  // Command limits applied to every frame (joint limits come from kRobot.limits).
  double kp_max;                  // N m / rad
  double kd_max;                  // N m s / rad
  // The damped safe state: kp = 0, kd = safe_kd, tau_ff = 0.
  double safe_kd;                 // N m s / rad
};

// 5 ms watchdogs: the motor's own CAN timeout is 25 ms; a jumping robot
// falls ~1.2 mm in 5 ms from rest, so 5 ticks loses nothing and tolerates a
// few lost frames. The IMU limits sit inside the sensor's full scale
// (2000 deg/s = 34.9 rad/s, 16 g = 157 m/s^2): a saturated reading is a fault.
inline constexpr SafetyParams kSafety{
    5,       // motor reply timeout
    5,       // IMU timeout
    0.1,     // quaternion norm error
    30.0,    // gyro rad/s
    150.0,   // accel m/s^2
    500.0,   // kp max = protocol range
    5.0,     // kd max = protocol range
    1.0,     // safe kd (same as the controller's SAFE damping)
};

struct StartupParams {
  int enter_spacing_ticks;        // at most one motor per bus enters motor mode per this many ticks
  int reply_timeout_ticks;        // a motor must answer within this after its enter frame
  int lost_timeout_ticks;         // after its first answer: silent for longer -> fault
  int hold_ticks;                 // zero-torque hold reading the initial posture
  int standup_ticks;              // interpolation from the measured to the standing posture
  int settle_ticks;               // PD hold at the standing posture before the hand-over
  double standup_kp;              // N m / rad, joint PD of the stand-up
  double standup_kd;              // N m s / rad
  double done_max_speed;          // rad/s: every joint slower than this at the hand-over
  double done_max_error;          // rad: every joint this close to the standing posture
  double tick_period;             // s per tick (reference speeds of the stand-up)
};

// 20 ms between two motors of one bus (users report kicks when two motors
// of one bus start within a few ms); 3 motors per bus -> all in motor mode
// after 40 ms. Stand-up over 1.5 s with the simulator's standing PD gains.
inline constexpr StartupParams kStartup{
    20,      // enter spacing
    50,      // reply timeout
    5,       // lost timeout (= the supervisor's motor watchdog)
    200,     // hold
    1500,    // stand-up
    500,     // settle
    80.0,    // kp
    3.0,     // kd
    0.5,     // done speed
    0.15,    // done error
    1e-3,    // 1 kHz
};

}  // namespace omnileap::config
