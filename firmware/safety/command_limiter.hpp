// The last filter before the CAN encoder: every field of every joint
// command is forced into the configured limits, and a joint whose command
// has a NaN/Inf field is replaced by the damped safe command of that joint.
//   q_ref  in [q_min, q_max]        (kRobot.limits, per joint type)
//   qd_ref in [-qd_max, qd_max]
//   kp     in [0, kp_max], kd in [0, kd_max]   (kSafety)
//   tau_ff in [-tau_max, tau_max]
// The arithmetic is the controller's (interface/command_limits.hpp);
// only these bounds are the firmware's. Pure functions, no heap.
#pragma once

#include "linker-free-config/params/safety_params.hpp"
#include "interface/command_limits.hpp"
#include "interface/robot_io.hpp"
#include "omnileap_config.hpp"

namespace omnileap::fw {

using LimitReport = CommandLimitReport;

// The bounds above for parameters p and joint limits lim.
constexpr CommandBounds safetyBounds(const config::SafetyParams& p, const config::JointLimits& lim) {
  CommandBounds b{};
  for (int k = 0; k < kJointsPerLeg; ++k) {
    JointCommandBounds& r = b.joint[k];
    r.q_ref = FieldRange{lim.q_min[k], lim.q_max[k]};
    r.qd_ref = FieldRange{-lim.qd_max[k], lim.qd_max[k]};
    r.kp = FieldRange{0.0, p.kp_max};
    r.kd = FieldRange{0.0, p.kd_max};
    r.tau_ff = FieldRange{-lim.tau_max[k], lim.tau_max[k]};
  }
  return b;
}

// Kp = 0, kd = safe_kd, tau_ff = 0, qd_ref = 0: the joint sags softly.
// q_ref (irrelevant with kp = 0) is 0 clamped into the joint's range, so
// even the safe frame satisfies withinLimits().
inline JointCommand dampedJoint(int joint, const config::SafetyParams& p = config::kSafety,
                                const config::JointLimits& lim = config::kRobot.limits) {
  return omnileap::dampedJoint(joint, safetyBounds(p, lim), p.safe_kd);
}
inline void dampedCommand(ActuatorCommand& out, const config::SafetyParams& p = config::kSafety,
                          const config::JointLimits& lim = config::kRobot.limits) {
  omnileap::dampedCommand(out, safetyBounds(p, lim), p.safe_kd);
}

// True when every field of c is finite and inside the limits of joint j.
inline bool withinLimits(int joint, const JointCommand& c, const config::SafetyParams& p = config::kSafety,
                         const config::JointLimits& lim = config::kRobot.limits) {
  return withinBounds(joint, c, safetyBounds(p, lim));
}

// Clamps in place (see above).
inline LimitReport limitCommand(ActuatorCommand& cmd, const config::SafetyParams& p = config::kSafety,
                                const config::JointLimits& lim = config::kRobot.limits) {
  return omnileap::limitCommand(cmd, safetyBounds(p, lim), p.safe_kd);
}

}  // namespace omnileap::fw
