// The motor law of one Mini Cheetah actuator, evaluated at every physics
// step from the controller's latest command (what the motor board does at
// its own 20-40 kHz, far faster than the 1 kHz command):
//   tau_cmd = kp (q_ref - q) + kd (qd_ref - qd) + tau_ff
// then the built-in model's actuator model (hil/sim/actuator_model.hpp): the
// firmware torque clamp and the battery torque-speed limit of the config's
// motor. Joint friction is MuJoCo's (joint damping and frictionloss in the
// MJCF), downstream of the motor, so the measured torque is the motor
// output alone, as on the robot.
#pragma once

#include <cmath>

#include "control/capi/omnileap_c.h"
#include "hil/sim/actuator_model.hpp"

namespace omnileap::mjtool {

struct MotorTorque {
  double commanded = 0.0;  // tau_cmd, before any limit
  double output = 0.0;     // what the motor delivers (and its current sensor reports)
};

// A command with a non-finite field is a motor switched off (zero torque),
// as in the built-in model.
inline MotorTorque motorLaw(const omnileap_joint_command& c, double q, double qd, const hil::ActuatorParams& a) {
  if (!(std::isfinite(c.q_ref) && std::isfinite(c.qd_ref) && std::isfinite(c.kp) && std::isfinite(c.kd) &&
        std::isfinite(c.tau_ff)))
    return MotorTorque{};
  MotorTorque t;
  t.commanded = c.kp * (c.q_ref - q) + c.kd * (c.qd_ref - qd) + c.tau_ff;
  t.output = hil::motorOutputTorque(a, t.commanded, qd);
  return t;
}

}  // namespace omnileap::mjtool
