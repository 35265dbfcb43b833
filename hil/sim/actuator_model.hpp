// One Mini Cheetah actuator as the simulator sees it (hil/sim/README.md).
//
//   1. the motor controller's PD (Ben Katz firmware):
//        tau_cmd = kp (q_ref - q) + kd (qd_ref - qd) + tau_ff
//   2. the firmware torque limit |tau_cmd| <= limits.tau_max (17/17/26 N m);
//   3. the torque-speed limit of a 3-phase motor on the battery (the model
//      of Cheetah-Software's sim): current i = tau_m / (1.5 KT), back-EMF
//      e = 2 KT GR qd, terminal voltage V = i R + e clamped to +-V_batt,
//      motor torque 1.5 KT (V - e) / R clamped to +-motor_tau_max, times GR;
//   4. joint friction downstream of the motor (not seen by its current
//      sensor): -damping qd - dry tanh(qd / v_eps).
// The torque the actuator reports is the output of 3 (what its current
// sensor measures); the joint receives 3 + 4.
//
// kt_scale = true torque constant / the constant the motor board assumes
// (1 on the nominal robot). The board turns the torque it is asked for into
// a current with its nominal KT and reports current x nominal KT, so step 3
// and the report are in nominal-KT units (the back-EMF uses the true KT);
// the joint gets kt_scale times the reported torque (motorShaftTorque).
#pragma once

#include "interface/robot_io.hpp"

namespace omnileap::hil {

struct ActuatorParams {
  double gear_ratio = 1.0;
  double motor_kt = 0.05;        // N m / A
  double resistance = 0.173;     // ohm
  double battery_voltage = 24;   // V
  double motor_tau_max = 3.0;    // N m at the motor
  double tau_max = 17.0;         // N m at the joint (firmware clamp)
  double damping = 0.01;         // N m s / rad
  double dry_friction = 0.2;     // N m
  double dry_friction_velocity = 0.1;  // rad/s, smoothing of the sign
  bool voltage_limit = true;     // step 3 on/off
  double kt_scale = 1.0;         // true / nominal torque constant (see above)
};

// Joint j (0..11) of `robot` (the build's robot by default), friction
// smoothing from kSim.
ActuatorParams actuatorParamsForJoint(int joint, const config::Robot& robot = config::kRobot);

// Step 1.
inline double pdTorque(const JointCommand& c, double q, double qd) {
  return c.kp * (c.q_ref - q) + c.kd * (c.qd_ref - qd) + c.tau_ff;
}
// Steps 2 and 3: the torque the motor delivers at joint speed qd when asked
// for tau_cmd (joint side).
double motorOutputTorque(const ActuatorParams& a, double tau_cmd, double qd);
// True when motorOutputTorque(a, tau_cmd, qd) == tau_cmd: inside the
// firmware clamp and, with the voltage limit on, inside the battery voltage
// and the motor torque limit. The set of such tau_cmd is an interval for a
// fixed qd (every bound is on |linear function of tau_cmd|).
inline bool motorPassesThrough(const ActuatorParams& a, double tau_cmd, double qd) {
  if (!(tau_cmd >= -a.tau_max && tau_cmd <= a.tau_max)) return false;
  if (!a.voltage_limit) return true;
  const double tau_motor = tau_cmd / a.gear_ratio;
  const double v_needed =
      tau_motor / (1.5 * a.motor_kt) * a.resistance + 2.0 * a.motor_kt * a.kt_scale * a.gear_ratio * qd;
  return v_needed >= -a.battery_voltage && v_needed <= a.battery_voltage && tau_motor >= -a.motor_tau_max &&
         tau_motor <= a.motor_tau_max;
}
// The largest |torque| available at joint speed qd in the direction `sign`
// (+1 or -1), i.e. motorOutputTorque(a, sign * huge, qd).
double availableTorque(const ActuatorParams& a, double sign, double qd);
// What the joint gets from the motor for a reported (nominal-KT) torque.
inline double motorShaftTorque(const ActuatorParams& a, double tau_reported) { return a.kt_scale * tau_reported; }
// Step 4 (always opposes qd; 0 at qd = 0).
double jointFriction(const ActuatorParams& a, double qd);

}  // namespace omnileap::hil
