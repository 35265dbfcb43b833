// Keep the torque a command asks for inside the joint torque limit.
//
// A Mini Cheetah motor board executes tau = kp (q_ref - q) + kd (qd_ref - qd)
// + tau_ff and saturates it at the limit. The WBC's tau_ff and the joint PD
// are computed separately, so on a hard landing their sum asked for more
// than the motor has; the saturation then cut whichever part happened to
// push the sum over, not what the controller would choose. Here, at the
// measured (q, qd) of the tick:
//   - if the PD part alone is inside margin * limit (at the measured state
//     and at the look-ahead state below), tau_ff is clamped so that the sum
//     stays inside at both;
//   - otherwise tau_ff = 0 and the PD targets are pulled towards the
//     measured state (q_ref = q + s (q_ref - q), qd_ref = qd + s (qd_ref -
//     qd)) with the s that puts the PD torque on margin * limit; the
//     direction of the correction is kept, only its size is limited.
#pragma once

#include "interface/robot_io.hpp"

namespace omnileap::jump {

// The torque the command asks for at (q, qd).
double commandedTorque(const JointCommand& c, double q, double qd);

// The command is applied later than its sample was taken (the tick plus
// the sensor and command latency), by which time the joint has moved: with
// lookahead_s > 0 the limit holds at (q, qd) and at (q + qd lookahead_s, qd)
// (and so at every state in between: the PD is linear in q); 0 = at the
// measured state only.
// Returns the number of joints whose command had to be limited.
int limitCommandedTorque(ActuatorCommand& cmd, const Vec12& q, const Vec12& qd, double margin,
                         double lookahead_s = 0.0);

}  // namespace omnileap::jump
