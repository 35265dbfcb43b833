// The last filter before the CAN encoder: every field of every joint
// command is forced into the configured limits, and a joint whose command
// has a NaN/Inf field is replaced by the damped safe command of that joint.
//   q_ref  in [q_min, q_max]        (kRobot.limits, per joint type)
//   qd_ref in [-qd_max, qd_max]
//   kp     in [0, kp_max], kd in [0, kd_max]   (kSafety)
//   tau_ff in [-tau_max, tau_max]
// Pure functions, no heap.
#pragma once

#include "common/safety_params.hpp"
#include "control/common/robot_io.hpp"
#include "omnileap_config.hpp"

namespace omnileap::fw {

struct LimitReport {
  int clamped = 0;     // joints with at least one field clamped
  int non_finite = 0;  // joints whose command was non-finite (sent damped)
};

// Kp = 0, kd = safe_kd, tau_ff = 0, qd_ref = 0: the joint sags softly.
// q_ref (irrelevant with kp = 0) is 0 clamped into the joint's range, so
// even the safe frame satisfies withinLimits().
JointCommand dampedJoint(int joint, const config::SafetyParams& p = config::kSafety,
                         const config::JointLimits& lim = config::kRobot.limits);
void dampedCommand(ActuatorCommand& out, const config::SafetyParams& p = config::kSafety,
                   const config::JointLimits& lim = config::kRobot.limits);

// True when every field of c is finite and inside the limits of joint j.
bool withinLimits(int joint, const JointCommand& c, const config::SafetyParams& p = config::kSafety,
                  const config::JointLimits& lim = config::kRobot.limits);

// Clamps in place (see above).
LimitReport limitCommand(ActuatorCommand& cmd, const config::SafetyParams& p = config::kSafety,
                         const config::JointLimits& lim = config::kRobot.limits);

}  // namespace omnileap::fw
